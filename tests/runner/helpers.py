"""Shared by the runner tests: short mission files, the ``fly`` command as a subprocess, log readers."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FLY_TIMEOUT_S = 120.0  # generous: a loaded 2-core machine; a short flight takes a few seconds


def write_mission(path: Path, *, name: str = "t_hover", duration_s: float = 1.5, initial: str = "air:5:0",
                  position_max_m: float = 2.0, extra_mission: str = "", extra_segment: str = "") -> Path:
    """A valid quadrotor hover mission (a hover segment that is the maneuver window) with one criterion."""
    path.write_text(f"""\
[mission]
name = "{name}"
airframe = "quadrotor"
description = "runner test: a short hover"
control_rate_hz = 200.0
{extra_mission}
[sil]
seed = 1
wind = "none"
initial = "{initial}"

[[segment]]
kind = "hover"
name = "hover"
duration_s = {duration_s}
maneuver = true
{extra_segment}
[[criterion]]
metric = "max_position_error_m"
max = {position_max_m}
""", encoding="utf-8")
    return path


def env() -> dict:
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT) + os.pathsep + e.get("PYTHONPATH", "")
    e["MPLBACKEND"] = "Agg"
    return e


def fly_cmd(*args) -> list[str]:
    return [sys.executable, "-m", "unicontrol_offboard", "fly", *map(str, args)]


def start_fly(*args, **popen) -> subprocess.Popen:
    popen.setdefault("stdin", subprocess.DEVNULL)
    return subprocess.Popen(fly_cmd(*args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=ROOT, env=env(), **popen)


def finish(proc: subprocess.Popen, timeout_s: float = FLY_TIMEOUT_S) -> subprocess.CompletedProcess:
    try:
        out, err = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGKILL)
        out, err = proc.communicate()
        raise AssertionError(f"fly did not finish in {timeout_s} s:\n{out}\n{err}") from None
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


def run_fly(*args, timeout_s: float = FLY_TIMEOUT_S) -> subprocess.CompletedProcess:
    return finish(start_fly(*args), timeout_s)


def read_report(log_dir: Path) -> dict:
    return json.loads((log_dir / "report.json").read_text(encoding="utf-8"))


def read_csv(path: Path) -> tuple[list[str], list[dict]]:
    """Header and rows (as dicts of str); comment lines (``#``) are skipped."""
    with open(path, newline="", encoding="utf-8") as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    reader = csv.reader(lines)
    header = next(reader)
    rows = [dict(zip(header, r)) for r in reader]
    return header, rows


def read_tlog(path: Path) -> list:
    """Every message of a .tlog through pymavlink's own reader (as its tools and ground stations read it)."""
    from pymavlink import mavutil

    conn = mavutil.mavlink_connection(str(path), dialect="common")
    msgs = []
    try:
        while True:
            m = conn.recv_match()
            if m is None:
                return msgs
            if m.get_type() != "BAD_DATA":
                msgs.append(m)
    finally:
        conn.close()


def children_of(pid: int) -> list[int]:
    """Direct child processes of ``pid`` (Linux /proc)."""
    kids = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            kids += [int(x) for x in (task / "children").read_text().split()]
        except OSError:
            pass
    return kids


def pid_alive(pid: int) -> bool:
    """True if ``pid`` exists and is not a zombie."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"
