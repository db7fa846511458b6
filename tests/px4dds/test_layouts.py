"""(a) Each struct of each message set serializes to PX4's wire layout: XCDR1 little-endian
header, and every field's known value at the byte offset computed from PX4's .msg field list."""
import math

import pytest

from px4dds.types.sets import MESSAGE_SETS
from tests.px4dds.msg_fields import EXPECTED, fields, layout, read_field
from tests.px4dds.samples import known_values

CDR_LE = bytes([0x00, 0x01, 0x00, 0x00])  # encapsulation: PLAIN_CDR, little-endian, options 0
CASES = sorted(EXPECTED)


def _equal(a, b) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    return a == b


@pytest.mark.parametrize("set_name,topic", CASES, ids=[f"{s}-{t}" for s, t in CASES])
def test_struct_fields_are_the_msg_fields(set_name, topic):
    idl = MESSAGE_SETS[set_name].idl(topic)
    declared = [name for name, _, _ in fields(EXPECTED[(set_name, topic)])]
    assert list(idl.__dataclass_fields__) == declared


@pytest.mark.parametrize("set_name,topic", CASES, ids=[f"{s}-{t}" for s, t in CASES])
def test_bytes_at_px4_offsets(set_name, topic):
    message = EXPECTED[(set_name, topic)]
    values = known_values(message)
    data = MESSAGE_SETS[set_name].idl(topic)(**values).serialize()
    assert data[:4] == CDR_LE
    payload = data[4:]
    offsets, size = layout(message)
    assert len(payload) == size
    for name, elem, count, offset in offsets:
        got = read_field(payload, elem, count, offset)
        want = values[name]
        pairs = zip(got, want) if count > 1 else [(got, want)]
        assert all(_equal(g, w) for g, w in pairs), f"{message}.{name} at offset {offset}"


@pytest.mark.parametrize("set_name,topic", CASES, ids=[f"{s}-{t}" for s, t in CASES])
def test_px4_bytes_deserialize(set_name, topic):
    """Bytes built by hand at PX4's offsets (as PX4 sends them) decode to the same values."""
    import struct

    from tests.px4dds.msg_fields import FORMATS

    message = EXPECTED[(set_name, topic)]
    values = known_values(message)
    offsets, size = layout(message)
    payload = bytearray(size)
    for name, elem, count, offset in offsets:
        items = values[name] if count > 1 else [values[name]]
        struct.pack_into("<" + FORMATS[elem] * count, payload, offset, *items)
    sample = MESSAGE_SETS[set_name].idl(topic).deserialize(CDR_LE + bytes(payload))
    for name, _, count, _ in offsets:
        got, want = getattr(sample, name), values[name]
        pairs = zip(got, want) if count > 1 else [(got, want)]
        assert all(_equal(g, w) for g, w in pairs), f"{message}.{name}"


def test_known_sizes():
    """Sizes a reader can cross-check with PX4's ucdr_topic_size_<msg>()."""
    sizes = {m: layout(m)[1] for m in ("ActuatorMotors", "ActuatorServos8", "ActuatorServos15",
                                       "VehicleOdometry", "VehicleCommand", "VehicleStatusV4")}
    assert sizes == {"ActuatorMotors": 68, "ActuatorServos8": 48, "ActuatorServos15": 76,
                     "VehicleOdometry": 114, "VehicleCommand": 56, "VehicleStatusV4": 83}
