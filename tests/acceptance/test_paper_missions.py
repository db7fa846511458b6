"""Acceptance in SIL (issue #4 §6): the six missions flown end to end — offboard process ⇄ UDP MAVLink ⇄
software Pixhawk ⇄ JSBSim at 1 kHz, lockstep, sensor noise and estimator latency on, fixed seed — in calm
air and in moderate turbulence. Each mission criterion (missions/*.toml: the paper's Sect. 5.3 results, or a
limit decided and explained in the mission file where our plant cannot reach the paper's figure) is one test.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from unicontrol_offboard.runner.csvlog import read_log

ROOT = Path(__file__).resolve().parents[2]
MISSIONS = ["quad_hover", "quad_rolling_flip_case1", "quad_rolling_flip_case2", "fw_level_flight",
            "fw_rolling_harrier", "fw_aggressive_turnaround"]
# "moderate turbulence, about 3 m/s for the quadrotor, 6 m/s for the fixed-wing" (W20, JSBSim Dryden,
# severity 4 "moderate")
TURBULENCE = {"quad": "turb:3:4", "fw": "turb:6:4"}
CASES = [(m, "calm") for m in MISSIONS] + [(m, "turbulence") for m in MISSIONS]

# Every case flies seed 1. The spread over seeds is measured with `unicontrol sweep MISSION --seeds 1-8
# [--wind SPEC]`; the limits and the figures behind them are in each mission file.


def _wind(mission: str, kind: str) -> str:
    return "none" if kind == "calm" else TURBULENCE["quad" if mission.startswith("quad") else "fw"]


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    """Fly all cases, two at a time (each flight is a lockstep ping-pong of two processes, about one core)."""
    base = tmp_path_factory.mktemp("acceptance")
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    pending = list(CASES)
    running: dict = {}
    out: dict = {}
    while pending or running:
        while pending and len(running) < 2:
            m, kind = pending.pop(0)
            d = base / f"{m}-{kind}"
            cmd = [sys.executable, "-m", "unicontrol_offboard", "fly", m, "--log-dir", str(d), "--wind", _wind(m, kind)]
            running[(m, kind)] = (subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE,
                                                   stderr=subprocess.STDOUT, text=True), d, time.monotonic())
        for key, (proc, d, t0) in list(running.items()):
            if proc.poll() is None:
                if time.monotonic() - t0 > 300:
                    proc.kill()
                continue
            text = proc.stdout.read()
            rep = d / "report.json"
            out[key] = (proc.returncode, json.loads(rep.read_text()) if rep.exists() else None, text)
            del running[key]
        time.sleep(0.05)
    return out


def _criteria_cases():
    from unicontrol_offboard.missions.loader import load_mission

    return [pytest.param(m, kind, c.name, id=f"{m}-{kind}-{c.name}")
            for m, kind in CASES for c in load_mission(m).criteria]


@pytest.mark.parametrize("mission,kind", CASES, ids=[f"{m}-{k}" for m, k in CASES])
def test_flight_completes_in_lockstep_at_200hz(reports, mission, kind):
    rc, rep, text = reports[(mission, kind)]
    assert rep is not None, text[-2000:]
    assert rep["completed"], rep.get("abort_reason")
    assert rep["control_rate_hz"] == pytest.approx(200.0, rel=0.01)
    assert rep["control_steps"] > 0.9 * 200.0 * rep["sim_time_s"]
    assert rc == (0 if rep["passed"] else 1)  # exit status follows the criteria


@pytest.mark.parametrize("mission,kind,criterion", _criteria_cases())
def test_criterion(reports, mission, kind, criterion):
    rc, rep, text = reports[(mission, kind)]
    assert rep is not None, text[-2000:]
    c = next(c for c in rep["criteria"] if c["name"] == criterion)
    assert c["passed"], f"{criterion} = {c['value']} (limit {c['limit']})"


def test_turnaround_actuators_as_the_paper_describes_them(reports):
    """Sect. 5.3.4 (Fig. 18): "At t = 0 s the elevator (u_3) saturates to give a large pitching moment, and the
    thruster (u_1) also saturates to increase the slipstream speed over the elevator" (Sect. 4.2.2); "just
    before t = 0.6 s [inverted level flight] ... the elevator deflection is near zero, but now the aircraft
    wants to roll 180° into level flight, and therefore the aileron saturates (u_2) ... by saturating the
    thruster"; "at the end of the maneuver ... all the control surfaces are near zero". The calm flight, from
    its CSV log. It also shows that the forward excursion (forward travel ≤ 3.5 m, see
    missions/fw_aggressive_turnaround.toml) is flown at full authority."""
    _, rep, text = reports[("fw_aggressive_turnaround", "calm")]
    assert rep is not None, text[-2000:]
    outputs, a = read_log(Path(rep["outputs"]["log"]))
    u = {name: a["u"][:, i] for i, name in enumerate(outputs)}  # PX4-normalised: throttle 0..1, servos -1..1
    phase, man = np.array(a["phase"]), a["maneuver"]
    full = {n: (u[n] >= 0.99) if n == "throttle" else (np.abs(u[n]) >= 0.99) for n in outputs}

    pitch_up = man & np.isin(phase, ["pitch_up", "inverted"])  # from t = 0 to inverted level flight
    assert pitch_up.sum() >= 40
    assert full["elevator"][pitch_up].mean() >= 0.85 and full["throttle"][pitch_up].mean() >= 0.85
    assert np.all(u["elevator"][pitch_up][:10] <= -0.99)  # saturated from the first steps, nose up (−1)

    roll_out = man & (phase == "roll_out")
    assert roll_out.sum() >= 20
    assert full["aileron"][roll_out].mean() >= 0.8 and full["throttle"][roll_out].mean() >= 0.8
    assert np.abs(u["elevator"][roll_out]).mean() <= 0.2  # "the elevator deflection is near zero"

    last = a["t"] >= a["t"][-1] - 1.0  # the end of the flight, level on the reversed heading
    for n in ("aileron", "elevator", "rudder"):
        assert np.abs(u[n][last]).max() <= 0.25, n
