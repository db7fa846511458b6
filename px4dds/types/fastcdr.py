"""Fast decoding of the fmu/in samples a vehicle reads every control step (the software Pixhawk's DDS face):
OffboardControlMode, ActuatorMotors, ActuatorServos, VehicleThrustSetpoint, VehicleTorqueSetpoint and
VehicleCommand.

Cyclone's Python decoder walks a struct field by field (20-26 µs per sample measured here — the largest share of
the DDS face's work per period); these layouts are fixed (``@final``, XCDR1, offsets checked against PX4 in
tests/px4dds/test_layouts.py), so one ``struct.unpack_from`` gives the same fields. Only plain CDR little endian
with its encapsulation header takes the fast path; anything else goes to Cyclone's own decoder.
tests/px4dds/test_fastcdr.py compares both on random samples. (The encoding side of the same idea, for the
topics the offboard side writes, is the offboard link's.)
"""

from __future__ import annotations

import struct

from cyclonedds.idl import IdlStruct

from px4dds.types import messages as m

_CDR_LE = b"\x00\x01"
_GENERIC = IdlStruct.__dict__["deserialize"].__func__


def _install(cls, fmt: str, fields: tuple) -> None:
    """Give ``cls`` a ``deserialize`` that unpacks ``fmt`` (little endian, XCDR1 padding written out as ``x``) into
    ``fields`` — (name, count): count 0 a scalar, else an array of that many elements."""
    unpack = struct.Struct("<" + fmt).unpack_from
    plan, i = [], 0
    for name, count in fields:
        plan.append((name, i, count))
        i += count or 1

    def deserialize(klass, data: bytes, has_header: bool = True, use_version_2=None):
        if not has_header or use_version_2 or data[:2] != _CDR_LE:
            return _GENERIC(klass, data, has_header=has_header, use_version_2=use_version_2)
        v = unpack(data, 4)
        return klass(**{name: (list(v[j:j + n]) if n else v[j]) for name, j, n in plan})

    cls.deserialize = classmethod(deserialize)


_STAMPS = (("timestamp", 0), ("timestamp_sample", 0))
_FLAGS = tuple((f, 0) for f in ("position", "velocity", "acceleration", "attitude", "body_rate"))

_install(m.OffboardControlMode, "Q7?", (("timestamp", 0),) + _FLAGS + (("thrust_and_torque", 0),
                                                                       ("direct_actuator", 0)))
_install(m.OffboardControlModeV114, "Q6?", (("timestamp", 0),) + _FLAGS + (("actuator", 0),))
_install(m.ActuatorMotors, "QQH2x12f", _STAMPS + (("reversible_flags", 0), ("control", 12)))
_install(m.ActuatorServos8, "QQ8f", _STAMPS + (("control", 8),))
_install(m.ActuatorServos15, "QQ15f", _STAMPS + (("control", 15),))
_install(m.VehicleThrustSetpoint, "QQ3f", _STAMPS + (("xyz", 3),))
_install(m.VehicleTorqueSetpoint, "QQ3f", _STAMPS + (("xyz", 3),))
_install(m.VehicleCommand, "Q4fddfIBBBxHB?", (("timestamp", 0),) + tuple((f"param{k}", 0) for k in range(1, 8))
         + tuple((f, 0) for f in ("command", "target_system", "target_component", "source_system",
                                  "source_component", "confirmation", "from_external")))
