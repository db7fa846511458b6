"""The fixed-wing prop-hang over the whole SIL loop (``missions/fw_hover.toml``: offboard process ⇄ UDP MAVLink ⇄
software Pixhawk ⇄ JSBSim, sensor noise and estimator latency on): the flight starts in the hang the plant held
through the prelude, and the mission's criteria pass — position within 0.5 m, thrust axis within 15° of the
vertical, no height lost."""

from __future__ import annotations

import json
import math

from unicontrol_offboard import frames as fr

from .helpers import read_csv, read_report, run_fly


def test_fw_hover_holds_the_hang_over_mavlink(tmp_path):
    out = tmp_path / "fw_hover"
    proc = run_fly("fw_hover", "--log-dir", out)
    plant_log = (out / "plant.log").read_text()
    stats = json.loads(next(ln for ln in plant_log.splitlines() if ln.startswith("STATS "))[6:])
    # lockstep all along: a fallback to wall-clock stepping on a loaded machine would fly another flight (and a
    # failure below would then not be the controller's)
    assert stats["lockstep_fallbacks"] == 0
    assert "released from the hang" in plant_log
    assert proc.returncode == 0, proc.stdout + proc.stderr
    rep = read_report(out)
    assert rep["passed"] and rep["completed"]
    m = rep["metrics"]
    assert m["max_position_error_m"] < 0.5 and m["max_tilt_error_deg"] < 15.0 and m["altitude_drop_m"] < 0.5
    _, rows = read_csv(out / "flight.csv")
    q0 = [float(rows[0][k]) for k in ("q0", "q1", "q2", "q3")]
    nose = fr.to_inertial(q0, (1.0, 0.0, 0.0))
    assert math.degrees(math.acos(min(1.0, -nose[2]))) < 1.0, "the flight starts in the hang (held until OFFBOARD)"
