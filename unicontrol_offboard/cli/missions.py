"""``unicontrol missions [PATH ...] [--json]`` — the missions there are to fly, and what each one does.

Lists the bundled missions and the mission files in the current folder (``*.toml`` with a ``[mission]`` table;
``fly NAME`` takes ``./NAME.toml`` before a bundled mission of that name), or those in the directories and files
given: its
name, airframe, whether the embedded SIL can fly it (the airframe has a JSBSim plant model; the others fly
only with ``fly --connect``), where it starts, its segments (the maneuver window marked ``*``), and its
criteria. Every file is loaded and validated as ``fly`` would load it: a malformed one is listed with its
error (file and key), the others still are, and the exit status is 2. Otherwise 0.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..airframe import load_airframe
from ..missions.loader import MissionError, load_mission, local_missions, shipped_missions


def add_parser(sub) -> None:
    p = sub.add_parser("missions", help="list the missions (name, airframe, segments, criteria)", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("paths", nargs="*", type=Path, metavar="PATH",
                   help="mission files or directories of them (default: the bundled ones and those here)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def mission_files(paths: list[Path]) -> list[Path]:
    from . import UsageError

    if not paths:
        here = local_missions()
        names = {p.stem for p in here}
        return here + [p for p in shipped_missions() if p.stem not in names]  # a local file shadows a bundled one
    files: list[Path] = []
    for p in paths:
        if p.is_dir():
            files += shipped_missions(p)
        elif p.is_file():
            files.append(p)
        else:
            raise UsageError(f"{p}: no such mission file or directory")
    return files


def describe(path: Path, sil: tuple[str, ...]) -> dict:
    """One mission's listing entry (``error`` instead of the rest when the file does not load)."""
    try:
        m = load_mission(path)
        airframe = load_airframe(m.airframe_file or m.airframe).name  # (load_mission has validated it)
    except MissionError as exc:
        return {"path": str(path), "name": path.stem, "error": str(exc)}
    return {
        "path": str(path), "name": m.name, "airframe": airframe, "sil": airframe in sil, "bundled": _bundled(path),
        "start": m.sil.initial, "description": m.description,
        "segments": [{"name": s.name, "kind": s.kind, "maneuver": s.maneuver} for s in m.segments],
        "criteria": [{"metric": c.metric, "comparator": c.comparator, "limit": c.limit} for c in m.criteria],
    }


def _bundled(path: Path) -> bool:
    from ..missions.loader import MISSIONS_DIR

    return path.resolve().parent == MISSIONS_DIR.resolve()


def run(args: argparse.Namespace) -> int:
    from ..runner.sil import sil_airframes

    sil = sil_airframes()
    entries = [describe(p, sil) for p in mission_files(args.paths)]
    bad = [e for e in entries if "error" in e]
    if args.json:
        print(json.dumps({"sil_airframes": list(sil), "missions": entries}, indent=2))
        return 2 if bad else 0
    if not entries:
        print("no mission files")
        return 0
    width = max(len(e["name"]) for e in entries)
    for e in entries:
        if "error" in e:
            print(f"{e['name']:<{width}}  error: {e['error']}")
            continue
        segs = " → ".join(s["kind"] + ("*" if s["maneuver"] else "") for s in e["segments"])
        where = "" if e["bundled"] else f"  ({e['path']})"
        print(f"{e['name']:<{width}}  {e['airframe']:<16} {'SIL' if e['sil'] else '---'}  {e['start']:<12} "
              f"{len(e['criteria'])} criteria  {segs}{where}")
        if e["description"]:
            print(f"{'':<{width}}  {e['description']}")
    print(f"(* the maneuver window the metrics cover; SIL: the embedded plant has this airframe "
          f"({', '.join(sil)}), --- only with fly --connect)")
    return 2 if bad else 0
