"""The flight report (JSON, issue #4 §5) and the end-of-flight summary table."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..airframe import AirframeError, load_airframe
from ..missions.loader import Mission
from ..missions.metrics import compute_metrics, lookup
from .flight import FlightResult


def _clean(x):
    """JSON has no NaN/inf: such values become null."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


def force_axis(airframe: str):
    """The airframe's thrust axis (body), or None if its file cannot be read (the report must not fail on it:
    the tilt metric is then left out)."""
    try:
        return load_airframe(airframe).force_axis_b
    except (AirframeError, OSError):
        return None


def build_report(mission: Mission, result: FlightResult, arrays: dict, extra: dict | None = None) -> dict:
    kind = next(s.kind for s in mission.segments if s.maneuver)
    metrics = (compute_metrics(arrays, kind, force_axis(mission.airframe_file or mission.airframe)) if arrays
               else {"error": "no control step was logged"})
    criteria = []
    for c in mission.criteria:
        v = lookup(metrics, c.metric)
        v = float(v) if isinstance(v, (int, float)) else math.nan
        criteria.append({"name": c.name, "value": v, "limit": c.limit, "comparator": c.comparator,
                         "passed": bool(result.completed and c.check(v))})
    lat = np.array(result.latencies_us) if result.latencies_us else np.array([math.nan])
    dts = np.array(result.dt_s) if result.dt_s else np.array([math.nan])
    report = {
        "mission": mission.name,
        "airframe": mission.airframe,
        "completed": bool(result.completed),
        "passed": bool(result.completed and all(c["passed"] for c in criteria)),
        "sim_time_s": result.sim_time_s,
        "wall_time_s": result.wall_time_s,
        "realtime_factor": result.sim_time_s / result.wall_time_s if result.wall_time_s > 0 else math.nan,
        "control_rate_hz": float(1.0 / np.median(dts)) if np.isfinite(dts).all() else math.nan,
        "latency_us": {"p50": float(np.percentile(lat, 50)), "p99": float(np.percentile(lat, 99)),
                       "max": float(lat.max())},
        "metrics": metrics,
        "criteria": criteria,
        "abort_reason": result.abort_reason,
        "control_steps": result.steps,
    }
    if extra:
        report.update(extra)
    return _clean(report)


def write_report(report: dict, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(report, indent=2, allow_nan=False) + "\n", encoding="utf-8")


def summary_table(report: dict) -> str:
    lines = [f"mission {report['mission']} ({report['airframe']}): "
             f"{'PASSED' if report['passed'] else 'FAILED'}"
             + ("" if report["completed"] else f" — not completed: {report.get('abort_reason')}")]
    rtf = report.get("realtime_factor")
    lat = report.get("latency_us", {})
    lines.append(f"  sim {report['sim_time_s']:.2f} s in {report['wall_time_s']:.2f} s wall"
                 f" ({rtf:.1f}× real time), control {report.get('control_rate_hz') or float('nan'):.1f} Hz,"
                 f" latency p50 {lat.get('p50') or float('nan'):.0f} µs p99 {lat.get('p99') or float('nan'):.0f} µs"
                 if rtf is not None else "  (no timing)")
    w = max([len(c["name"]) for c in report["criteria"]] + [9])
    lines.append(f"  {'criterion':<{w}}  {'value':>10}  {'limit':>10}  result")
    for c in report["criteria"]:
        op = "≤" if c.get("comparator", "max") == "max" else "≥"
        val = "n/a" if c["value"] is None else f"{c['value']:.3f}"
        lines.append(f"  {c['name']:<{w}}  {val:>10}  {op}{c['limit']:>9.3f}  {'pass' if c['passed'] else 'FAIL'}")
    return "\n".join(lines)
