"""(b) Round trip through real Cyclone DDS participants in two processes on loopback, with the
generated configuration: every topic of a message set, both directions, every field compared."""
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from cyclonedds.sub import InvalidSample

from px4dds.config import open_participant, pick_free_domain
from px4dds.endpoints import offboard_side
from px4dds.types.sets import MESSAGE_SETS
from tests.px4dds.msg_fields import EXPECTED
from tests.px4dds.peer_process import same
from tests.px4dds.samples import known_values

ROOT = Path(__file__).resolve().parents[2]


def _run_offboard_side(domain_id, set_name, namespace, proc, seconds=8.0):
    message_set = MESSAGE_SETS[set_name]
    side = offboard_side(open_participant(domain_id), message_set, namespace)
    in_samples = {k: message_set.idl(k)(**known_values(EXPECTED[(set_name, k)]))
                  for k in side.writers}
    received, deadline = {}, time.monotonic() + seconds
    while time.monotonic() < deadline and (len(received) < len(side.readers)
                                           or proc.poll() is None):
        for key, writer in side.writers.items():
            writer.write(in_samples[key])
        for key, reader in side.readers.items():
            for sample in reader.take(N=4):
                if isinstance(sample, InvalidSample):
                    continue
                received.setdefault(key, same(sample, EXPECTED[(set_name, key)]))
        time.sleep(0.01)
    return side, received


@pytest.mark.parametrize("set_name,namespace", [("1.18", "uav_1")])
def test_two_process_round_trip(set_name, namespace):
    domain_id = pick_free_domain(start=40)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    args = [sys.executable, "-m", "tests.px4dds.peer_process", str(domain_id), set_name]
    proc = subprocess.Popen(args + ([namespace] if namespace else []), cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        side, received = _run_offboard_side(domain_id, set_name, namespace, proc)
        out, err = proc.communicate(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, out + err
    lines = [ln for ln in out.splitlines() if ln.startswith("GOT ")]
    assert sorted(lines) == sorted(f"GOT {k} OK" for k in side.writers), out
    assert received == {k: None for k in side.readers}, received


@pytest.mark.parametrize("set_name", ["1.15", "1.16"])
def test_in_process_round_trip(set_name):
    """The other sets through real writers and readers too (one process: keeps the suite fast)."""
    from px4dds.endpoints import px4_side

    message_set = MESSAGE_SETS[set_name]
    domain_id = pick_free_domain(start=50)
    vehicle = px4_side(open_participant(domain_id), message_set)
    offboard = offboard_side(open_participant(domain_id), message_set)
    writers = {**vehicle.writers, **offboard.writers}
    readers = {**offboard.readers, **vehicle.readers}
    received, deadline = {}, time.monotonic() + 5.0
    while len(received) < len(readers) and time.monotonic() < deadline:
        for key, writer in writers.items():
            writer.write(message_set.idl(key)(**known_values(EXPECTED[(set_name, key)])))
        for key, reader in readers.items():
            for sample in reader.take(N=4):
                if not isinstance(sample, InvalidSample):
                    received.setdefault(key, same(sample, EXPECTED[(set_name, key)]))
        time.sleep(0.01)
    assert received == {k: None for k in message_set.topics}
