"""``unicontrol plot RUN`` — the PNG figures of a flight already flown, from its CSV log.

RUN is a flight's log directory (``runs/MISSION``, ``--log-dir``) or its ``flight.csv``. Useful after a
flight without ``--plot`` — a real vehicle, a sweep's kept logs — or on another machine than the one that
flew. The figures are the ones ``fly --plot`` writes (position, attitude, actuators; time from the maneuver
start), into ``--out`` (default: next to the log). Exit status 0, or 2 when RUN is not a flight log.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def add_parser(sub) -> None:
    p = sub.add_parser("plot", help="PNG figures of a flight already flown, from its CSV log", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", type=Path, help="a flight's log directory (with flight.csv) or the flight.csv itself")
    p.add_argument("--out", type=Path, metavar="DIR", help="where the PNGs go (default: the log's directory)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from . import UsageError
    from ..runner.csvlog import LogFormatError, read_log
    from ..runner.plots import plot_flight

    csv_path = args.run / "flight.csv" if args.run.is_dir() else args.run
    if not csv_path.is_file():
        raise UsageError(f"{csv_path}: no such flight log")
    try:
        outputs, arrays = read_log(csv_path)
    except LogFormatError as exc:
        raise UsageError(str(exc)) from None
    if not arrays:
        raise UsageError(f"{csv_path}: the log has no control steps")
    title = csv_path.parent.name
    try:  # the mission's name, when the report that the flight left beside its log says it
        title = json.loads((csv_path.parent / "report.json").read_text(encoding="utf-8"))["mission"]
    except (OSError, ValueError, KeyError, TypeError):
        pass
    paths = plot_flight(arrays, outputs, args.out or csv_path.parent, title)
    print("plots: " + ", ".join(str(p) for p in paths))
    return 0
