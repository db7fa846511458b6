"""``unicontrol sweep MISSION [MISSION ...] --seeds SPEC`` — a robustness campaign against the embedded SIL.

Flies each mission once per seed (sensor noise and turbulence realisation) by running ``unicontrol fly``
as subprocesses, ``--jobs`` at a time (each flight is two processes in lockstep ping-pong, about one core),
reads every flight's report.json and prints, per mission, one row per criterion: limit, pass count, min /
median / max of the value across seeds and the worst seed; then how many seeds passed every criterion and the
median realtime factor. Flights that crash or leave no report count as failures and are listed.

SPEC: ``1-8`` (a range), ``1,3,5`` (a list; items may be ranges) or ``8`` (seeds 1..8).
Exit status: 0 every flight passed every criterion, 1 otherwise, 2 bad input.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path


def add_parser(sub) -> None:
    p = sub.add_parser("sweep", help="fly missions once per seed against the embedded SIL, tabulate the criteria",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("missions", nargs="+", metavar="MISSION", help="mission name (missions/NAME.toml) or .toml path")
    p.add_argument("--seeds", required=True, metavar="SPEC", help="1-8, 1,3,5 or 8 (= 1..8)")
    p.add_argument("--wind", metavar="SPEC", help="wind for every flight (default: each mission's), e.g. turb:6:4")
    p.add_argument("--jobs", type=int, default=2, metavar="N", help="flights at a time (default 2, ~1 core each)")
    p.add_argument("--plant-set", dest="plant_set", action="append", default=[], metavar="NAME=VALUE",
                   help="plant parameter for every flight (model mismatch), e.g. thrust_scale=0.9")
    p.add_argument("--gain", dest="gains", action="append", default=[], metavar="[SEGMENT:]NAME=VALUE",
                   help="controller gain for every flight, as `fly --gain` (NAME=VALUE everywhere, "
                        "SEGMENT:NAME=VALUE for one segment)")
    p.add_argument("--json", type=Path, metavar="PATH", help="also write the results as JSON")
    p.add_argument("--log-dir", type=Path, metavar="DIR", help="keep each flight's logs in DIR/MISSION-sN "
                   "(default: a temporary directory, removed afterwards)")
    p.add_argument("--flight-timeout", type=float, default=600.0, metavar="S",
                   help="wall seconds before a flight is stopped and counted as failed (default 600)")
    p.set_defaults(func=run)


def parse_seeds(spec: str) -> list[int]:
    """``"1-8"`` / ``"1,3,5"`` / ``"8"`` (= 1..8) → sorted seeds. Raises UsageError naming --seeds."""
    from . import UsageError

    def bad(why: str):
        return UsageError(f"--seeds {spec!r}: {why} (expected e.g. 1-8, 1,3,5 or 8 for seeds 1..8)")

    items = [s.strip() for s in spec.split(",")]
    if len(items) == 1 and items[0].isdigit():
        n = int(items[0])
        if n < 1:
            raise bad("the number of seeds must be at least 1")
        return list(range(1, n + 1))
    seeds: list[int] = []
    for item in items:
        lo, dash, hi = item.partition("-")
        if not lo.isdigit() or (dash and not hi.isdigit()):
            raise bad(f"{item!r} is not a seed or a range A-B" if item else "empty item")
        a, b = int(lo), int(hi) if dash else int(lo)
        if b < a:
            raise bad(f"range {item!r} is empty")
        seeds.extend(range(a, b + 1))
    if len(set(seeds)) != len(seeds):
        raise bad("a seed is given twice")
    return sorted(seeds)


@dataclass
class Flight:
    mission: str       # the argument as given (name or path), passed to fly
    name: str          # the mission's own name
    seed: int
    log_dir: Path
    gains: list = field(default_factory=list)  # the --gain items that apply to this mission
    rc: int | None = None
    report: dict | None = None
    note: str = ""     # last stderr line (or why it was stopped)
    proc: subprocess.Popen | None = field(default=None, repr=False)

    @property
    def passed(self) -> bool:
        return self.rc == 0 and self.report is not None and bool(self.report.get("passed"))

    @property
    def crashed(self) -> bool:
        return self.report is None or self.rc not in (0, 1) or not self.report.get("completed")


def _fly_cmd(f: Flight, args) -> list[str]:
    cmd = [sys.executable, "-m", "unicontrol_offboard", "fly", f.mission, "--seed", str(f.seed),
           "--log-dir", str(f.log_dir)]
    if args.wind is not None:
        cmd += ["--wind", args.wind]
    for s in args.plant_set:
        cmd += ["--plant-set", s]
    for g in f.gains:
        cmd += ["--gain", g]
    return cmd


def gains_for(segment_names: list[str], items: list[str]) -> list[str]:
    """The ``--gain`` items one mission of a sweep flies: every mission-wide ``NAME=VALUE``, and the
    ``SEGMENT:NAME=VALUE`` items whose segment it has (several missions rarely share their segment names)."""
    from ..missions.loader import GainOverrideError, split_gain_item

    out = []
    for item in items:
        try:
            seg = split_gain_item(item)[0]
        except GainOverrideError:
            seg = None  # malformed: every mission gets it, and fly refuses it by name
        if seg is None or seg in segment_names:
            out.append(item)
    return out


def _last_line(path: Path) -> str:
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return ""
    lines = [ln.strip() for ln in text.replace("\r", "\n").splitlines() if ln.strip()]
    return lines[-1] if lines else ""


def _finish(f: Flight) -> None:
    f.rc = f.proc.returncode if f.rc is None else f.rc
    f.proc = None
    rep = f.log_dir / "report.json"
    try:
        f.report = json.loads(rep.read_text()) if rep.is_file() else None
    except (OSError, ValueError):
        f.report = None
    last = _last_line(f.log_dir / "fly.stderr")
    f.note = f"{f.note}; {last}" if f.note and last else (f.note or last)


def fly_all(flights: list[Flight], args) -> Flight | None:
    """Run the flights ``args.jobs`` at a time. Returns the first flight refused as bad input (exit 2), if any."""
    pending, running, done = list(flights), [], 0
    try:
        while pending or running:
            while pending and len(running) < args.jobs:
                f = pending.pop(0)
                f.log_dir.mkdir(parents=True, exist_ok=True)
                (f.log_dir / "report.json").unlink(missing_ok=True)  # never read a stale report
                with open(f.log_dir / "fly.stdout", "w") as out, open(f.log_dir / "fly.stderr", "w") as err:
                    f.proc = subprocess.Popen(_fly_cmd(f, args), stdout=out, stderr=err, stdin=subprocess.DEVNULL)
                running.append((f, time.monotonic()))
            for item in list(running):
                f, t0 = item
                if f.proc.poll() is None:
                    if time.monotonic() - t0 > args.flight_timeout:
                        _stop(f.proc)
                        f.note = f"stopped after {args.flight_timeout:g} s wall"
                    else:
                        continue
                _finish(f)
                running.remove(item)
                done += 1
                state = "passed" if f.passed else ("CRASHED" if f.crashed else "failed")
                print(f"[{done}/{len(flights)}] {f.name} seed {f.seed}: {state} (exit {f.rc})", file=sys.stderr)
                if f.rc == 2:
                    return f
            time.sleep(0.05)
    finally:
        for f, _ in running:  # interrupted or bad input: stop what we started (fly leaves offboard on SIGTERM)
            if f.proc is not None:
                _stop(f.proc)
    return None


def _stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    try:
        proc.wait(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def _finite(v) -> float | None:
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def _criterion(f: Flight, name: str) -> tuple[float | None, bool]:
    """(value, passed) of one criterion in a flight's own report; (None, False) without one."""
    for c in (f.report or {}).get("criteria", []):
        if c.get("name") == name:
            return _finite(c.get("value")), bool(c.get("passed"))
    return None, False


def summarise(mission, flights: list[Flight]) -> dict:
    """Per criterion: values by seed, pass count, min / median / max, worst seed (a missing value is worst)."""
    rows = []
    for c in mission.criteria:
        results = {f.seed: _criterion(f, c.name) for f in flights}
        by_seed = {seed: v for seed, (v, _) in results.items()}
        nums = [v for v in by_seed.values() if v is not None]
        sign = 1.0 if c.comparator == "max" else -1.0  # "max": larger is worse; "min": smaller is worse
        worst = max(by_seed, key=lambda s: math.inf if by_seed[s] is None else sign * by_seed[s])
        rows.append({
            "name": c.name, "limit": c.limit, "comparator": c.comparator,
            "passed": sum(ok for _, ok in results.values()),
            "values": {str(s): v for s, v in by_seed.items()},
            "min": min(nums) if nums else None, "median": statistics.median(nums) if nums else None,
            "max": max(nums) if nums else None, "worst_seed": worst,
            "no_value": [seed for seed, v in by_seed.items() if v is None],  # not in min / median / max
        })
    rtf = [v for v in (_finite(f.report.get("realtime_factor")) for f in flights if not f.crashed) if v is not None]
    return {
        "airframe": mission.airframe, "seeds": [f.seed for f in flights],
        "seeds_passed": sum(f.passed for f in flights),
        "median_realtime_factor": statistics.median(rtf) if rtf else None,
        "criteria": rows,
        "flights": {str(f.seed): {"exit_code": f.rc, "passed": f.passed, "crashed": f.crashed,
                                  "realtime_factor": _finite((f.report or {}).get("realtime_factor")),
                                  "last_stderr_line": f.note} for f in flights},
    }


def _fmt(v) -> str:
    return "n/a" if v is None else f"{v:.3f}"


def print_table(name: str, s: dict) -> None:
    n = len(s["seeds"])
    print(f"{name} ({s['airframe']}), {n} seed{'s' if n != 1 else ''}, wind {s['wind']}"
          + (f", gains {' '.join(s['gain_overrides'])}" if s.get("gain_overrides") else ""))
    w = max([len(r["name"]) for r in s["criteria"]] + [9])
    print(f"  {'criterion':<{w}}  {'limit':>11}  {'pass':>5}  {'min':>9}  {'median':>9}  {'max':>9}  worst")
    for r in s["criteria"]:
        op = "≤" if r["comparator"] == "max" else "≥"
        print(f"  {r['name']:<{w}}  {op} {r['limit']:>9.3f}  {str(r['passed']) + '/' + str(n):>5}  "
              f"{_fmt(r['min']):>9}  {_fmt(r['median']):>9}  {_fmt(r['max']):>9}  seed {r['worst_seed']}"
              + (f" (no value: seed {', '.join(map(str, r['no_value']))})" if r["no_value"] else ""))
    rtf = s["median_realtime_factor"]
    print(f"  all criteria passed: {s['seeds_passed']}/{n} seeds; median realtime_factor "
          + ("n/a" if rtf is None else f"{rtf:.1f}×"))
    for seed, fl in s["flights"].items():
        if fl["crashed"]:
            print(f"  seed {seed}: crashed or no report, exit {fl['exit_code']}: {fl['last_stderr_line']}")
    print()


def run(args: argparse.Namespace) -> int:
    from . import UsageError
    from .options import check_wind_option, load_with_gains, parse_plant_sets

    seeds = parse_seeds(args.seeds)
    if args.jobs < 1:
        raise UsageError("--jobs must be at least 1")
    if args.flight_timeout <= 0:
        raise UsageError("--flight-timeout must be positive")
    parse_plant_sets(args.plant_set)  # NAME=VALUE form; the plant judges names and values (a refusal exits 2)
    if args.wind is not None:
        check_wind_option(args.wind)
    missions = []
    for m in args.missions:
        mission, _ = load_with_gains(m, [], sil=True)  # a bad mission or airframe: refused before any flight
        if any(mission.name == other.name for _, other, _ in missions):
            raise UsageError(f"mission {mission.name} is given twice")
        names = [seg.name for seg in mission.segments]
        mine = gains_for(names, args.gains)
        load_with_gains(m, mine)  # a bad --gain value: refused before any flight
        missions.append((m, mission, mine))
    for item in args.gains:  # a segment item that no mission has is a typo, not a choice
        if not any(item in mine for _, _, mine in missions):
            from ..missions.loader import split_gain_item
            raise UsageError(f"--gain {item!r}: no mission given has a segment {split_gain_item(item)[0]!r}")
    with tempfile.TemporaryDirectory(prefix="unicontrol-sweep-") as tmp:
        base = args.log_dir or Path(tmp)
        flights = [Flight(m, mission.name, s, base / f"{mission.name}-s{s}", mine)
                   for m, mission, mine in missions for s in seeds]
        refused = fly_all(flights, args)
        if refused is not None:
            why = refused.note.removeprefix("unicontrol: error: ")
            raise UsageError(f"{refused.name} seed {refused.seed}: the flight refused its input: {why}")
    out = {"seeds": seeds, "wind": args.wind, "plant_set": list(args.plant_set), "gains": list(args.gains),
           "missions": {}}
    for m, mission, mine in missions:
        s = summarise(mission, [f for f in flights if f.name == mission.name])
        s["wind"] = args.wind or mission.sil.wind
        s["gain_overrides"] = list(mine)
        out["missions"][mission.name] = s
        print_table(mission.name, s)
    out["passed"] = all(f.passed for f in flights)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(out, indent=2, allow_nan=False) + "\n")
    return 0 if out["passed"] else 1
