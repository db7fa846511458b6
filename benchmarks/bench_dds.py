"""px4dds on this machine: how long two processes take to match, and one-way latency.

    python benchmarks/bench_dds.py [--repeats N] [--rate-hz R] [--seconds S]

Match time: a child process opens the vehicle side of the 1.16 set (px4dds.endpoints.px4_side)
while the offboard side already runs here; the child reports the time to create its participant
and endpoints, then the time until all its writers and readers are matched. Latency: the
offboard side writes ActuatorMotors at R Hz with timestamp_sample = CLOCK_MONOTONIC ns, the child
takes them through a WaitSet and reports now - timestamp_sample (same clock in both processes).
All on 127.0.0.1 with px4dds.config's generated configuration.
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from px4dds.config import loopback_uri  # noqa: E402

os.environ.setdefault("CYCLONEDDS_URI", loopback_uri())


def _all_matched(side) -> bool:
    return (all(w.get_matched_subscriptions() for w in side.writers.values())
            and all(r.get_matched_publications() for r in side.readers.values()))


def _open_and_time(domain_id: int, which: str, set_name: str = "1.16"):
    from px4dds.config import open_participant
    from px4dds.endpoints import offboard_side, px4_side
    from px4dds.types.sets import MESSAGE_SETS

    t0 = time.monotonic()
    opener = px4_side if which == "vehicle" else offboard_side
    side = opener(open_participant(domain_id), MESSAGE_SETS[set_name])
    t1 = time.monotonic()
    side.created_at = t1
    while not _all_matched(side):
        if time.monotonic() - t1 > 20:
            return side, (t1 - t0) * 1e3, float("nan")
        time.sleep(0.0002)
    return side, (t1 - t0) * 1e3, (time.monotonic() - t1) * 1e3


def child(domain_id: int, seconds: float) -> None:
    """Vehicle side: report match time, then latency of ActuatorMotors samples."""
    from cyclonedds.core import ReadCondition, SampleState, ViewState, InstanceState, WaitSet
    from cyclonedds.util import duration

    side, create_ms, match_ms = _open_and_time(domain_id, "vehicle")
    print(json.dumps({"create_ms": create_ms, "match_ms": match_ms,
                      "created_at": side.created_at}), flush=True)
    reader = side.readers["actuator_motors"]
    waitset = WaitSet(reader.participant)
    waitset.attach(ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any))
    lat_us, end = [], time.monotonic() + seconds
    while time.monotonic() < end:
        waitset.wait(duration(milliseconds=100))
        now = time.monotonic_ns()
        for s in reader.take(N=64):
            if hasattr(s, "timestamp_sample") and s.timestamp_sample:
                lat_us.append((now - s.timestamp_sample) / 1e3)
    print(json.dumps({"latency_us": lat_us}), flush=True)


def _pct(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))] if values else float("nan")


def run(repeats: int, rate_hz: float, seconds: float) -> None:
    from px4dds.config import pick_free_domain
    from px4dds.types.messages import ActuatorMotors

    first_here, first_child, create, lat = [], [], [], []
    for i in range(repeats):
        domain_id = pick_free_domain(start=150 + i)
        from px4dds.config import open_participant
        from px4dds.endpoints import offboard_side
        from px4dds.types.sets import MESSAGE_SETS
        side = offboard_side(open_participant(domain_id), MESSAGE_SETS["1.16"])
        proc = subprocess.Popen([sys.executable, __file__, "--child", str(domain_id),
                                 "--seconds", str(seconds)], stdout=subprocess.PIPE, text=True)
        msg = json.loads(proc.stdout.readline())
        first_child.append(msg["match_ms"])
        create.append(msg["create_ms"])
        while not _all_matched(side):
            time.sleep(0.0002)
        first_here.append((time.monotonic() - msg["created_at"]) * 1e3)
        period, nxt = 1.0 / rate_hz, time.monotonic()
        end = nxt + seconds - 0.3
        while time.monotonic() < end:
            side.writers["actuator_motors"].write(ActuatorMotors(timestamp_sample=time.monotonic_ns()))
            nxt += period
            time.sleep(max(0.0, nxt - time.monotonic()))
        lat += json.loads(proc.stdout.readline())["latency_us"]
        proc.wait(timeout=10)
    print(f"child (vehicle side, 10 topics) creates participant + endpoints in {_fmt(create)} ms")
    print(f"then all its writers/readers match the running offboard side in {_fmt(first_child)} ms")
    print(f"the running offboard side has matched all of them {_fmt(first_here)} ms after the "
          "child created its endpoints")
    print(f"one-way latency ActuatorMotors at {rate_hz:g} Hz, {len(lat)} samples: "
          f"p50 {_pct(lat, 0.5):.0f} us, p99 {_pct(lat, 0.99):.0f} us, max {max(lat):.0f} us")


def _fmt(values) -> str:
    return f"median {_pct(values, 0.5):.1f}, max {max(values):.1f} (n={len(values)})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--rate-hz", type=float, default=1000.0)
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--child", type=int, default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child is not None:
        child(args.child, args.seconds)
    else:
        run(args.repeats, args.rate_hz, args.seconds)


if __name__ == "__main__":
    main()
