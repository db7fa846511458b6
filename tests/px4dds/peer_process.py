"""A second process for the round-trip test: the vehicle side of PX4's bridge.

Writes every fmu/out topic of a message set with known values (tests.px4dds.samples) and reads
every fmu/in topic; prints 'GOT <topic> OK' or 'GOT <topic> BAD <field>' once per in-topic, then
'DONE' (or 'TIMEOUT'). Run: python -m tests.px4dds.peer_process DOMAIN SET [NAMESPACE].
"""
import sys
import time

from cyclonedds.sub import InvalidSample

from px4dds.config import open_participant
from px4dds.endpoints import px4_side
from px4dds.types.sets import MESSAGE_SETS
from tests.px4dds.msg_fields import EXPECTED, fields
from tests.px4dds.samples import known_values


def same(sample, message: str) -> str | None:
    """Name of the first field of `sample` that differs from known_values(message) (float32
    fields compared after rounding to float32), or None."""
    import struct
    values = known_values(message)
    for name, elem, count in fields(message):
        want = values[name] if count > 1 else [values[name]]
        if elem == "float32":
            want = [struct.unpack("<f", struct.pack("<f", w))[0] for w in want]
        got = getattr(sample, name)
        if (list(got) if count > 1 else [got]) != want:
            return name
    return None


def main(domain_id: int, set_name: str, namespace: str | None, seconds: float = 8.0) -> int:
    message_set = MESSAGE_SETS[set_name]
    side = px4_side(open_participant(domain_id), message_set, namespace)
    out_samples = {k: message_set.idl(k)(**known_values(EXPECTED[(set_name, k)]))
                   for k in side.writers}
    pending = set(side.readers)
    deadline = time.monotonic() + seconds
    while pending and time.monotonic() < deadline:
        for key, writer in side.writers.items():
            writer.write(out_samples[key])
        for key in list(pending):
            for sample in side.readers[key].take(N=4):
                if isinstance(sample, InvalidSample):  # writer gone: no data in it
                    continue
                bad = same(sample, EXPECTED[(set_name, key)])
                print(f"GOT {key} {'OK' if bad is None else 'BAD ' + bad}", flush=True)
                pending.discard(key)
                break
        time.sleep(0.01)
    # keep writing a little longer so the other side finishes reading fmu/out
    end = time.monotonic() + 0.3
    while time.monotonic() < end:
        for key, writer in side.writers.items():
            writer.write(out_samples[key])
        time.sleep(0.01)
    print("DONE" if not pending else "TIMEOUT " + ",".join(sorted(pending)), flush=True)
    return 0 if not pending else 1


if __name__ == "__main__":
    ns = sys.argv[3] if len(sys.argv) > 3 else None
    sys.exit(main(int(sys.argv[1]), sys.argv[2], ns))
