"""Acceptance in SIL (issue #4 §6): the six missions flown end to end — offboard process ⇄ UDP MAVLink ⇄
software Pixhawk ⇄ JSBSim at 1 kHz, lockstep, sensor noise and estimator latency on, fixed seed — in calm
air and in moderate turbulence. Each mission criterion (missions/*.toml: the paper's Sect. 5.3 results as
the issue states them) is one test.

Known gaps are marked ``xfail`` with the measured reason: they run every time and are reported, never
skipped. Gaps far from their limit are strict (the suite fails if one starts passing, so the marker cannot go
stale); gaps within a few per cent of their limit are not strict, since the noise realisation moves them.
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
# [--wind SPEC]` (README, "Robustness across seeds"); the figures in brackets below are from that command.
KNOWN_GAPS = {
    ("fw_aggressive_turnaround", "calm", "forward_travel_m"):
        "3.24 m > 3 m [0/8 seeds, 3.22-3.25 m]: the pitch-up reaches 90 deg at 0.32 s, as the paper's does "
        "('the pitch estimate climbs up to 90 deg at t = 0.3 s', Sect. 5.3.4; elevator and thrust saturated from "
        "the first step), and at 8 m/s over the ground the aircraft has covered 2.7 m by then. Into a steady "
        "headwind it travels less (seed 1: 2.69 m in 2 m/s, 2.40 m in 3 m/s; the paper's day had 10-12 kn average wind, Sect. 5.2.2)",
}
# The rolling harrier's side drift (calm seed 1): a least-squares fit of the lateral acceleration to the roll
# angle φ gives 9.3 m/s² at 2φ (the wing's normal force with the nose held 15° up tilts sideways as it rolls)
# and 3.7 m/s² at φ; starting such a force at φ = 0 leaves a mean sideways velocity, and the PD law settles
# ~0.8 m off the line (1.3 m in turbulence, seed 1). The mission's position integral takes it away
# (missions/fw_rolling_harrier.toml; turbulence 5/8 -> 8/8 seeds). Tried, 8 seeds each, not kept: ramping
# the roll rate up at 1500-6000°/s² (worse), an inertial-frame integral of the attitude error (K_ai 50-150:
# seed 1 still 1.02-1.20 m), stiffer position gains (K_pp 0.3: pitch/yaw error past 20° on seeds 4 and 6).
BORDERLINE: set = set()  # none at present: every gap above is consistently failing over seeds 1-8
# The turnaround in moderate turbulence: the roll-out starts at ~2 m/s airspeed, where only the slipstream
# gives authority. It used to settle on its heading within 1.5 s on 3/8 seeds only: from inverted both ways
# round to level are ~180°, and when a gust tipped Eq. (13)'s shorter-way choice to positive roll the nose fell
# to -50° and the heading swung ~30° (seeds 1, 3, 6; 3.4 m banked recovery on seed 1). The mission now always
# rolls out the negative way (roll_out_direction, missions/fw_aggressive_turnaround.toml): seed 1 settles at
# 1.00 s with 0.29 m lateral travel [24 seeds: time 22/24, lateral 22/24, altitude 23/24, forward 0/24].
# Rolling out about the nose instead of onto the reversed heading, or switching to the roll-out nearer inverted
# level (15-20°), was tried and is worse (calm too). Also tried, 8 seeds each, and not kept: a roll-out
# reference that rolls at 540-1000°/s instead of stepping to level (calm lateral 0.6-2.4 m); waiting for the
# pitch rate to fall below 120-200°/s before the roll-out, as the paper's elevator is "near zero" then (calm
# time 1.50-1.55 s); limiting each surface on its own instead of roll and pitch together (calm lateral 0.22 m,
# but seeds 1 and 4 never settle on the heading). None moves the forward travel.
KNOWN_GAPS[("fw_aggressive_turnaround", "turbulence", "forward_travel_m")] = (
    "turnaround in turbulence: forward travel as in calm air (3.14 m on seed 1; 3.02-3.40 m over 24 seeds)")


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

    params = []
    for m, kind in CASES:
        for c in load_mission(m).criteria:
            marks = []
            gap = KNOWN_GAPS.get((m, kind, c.metric))
            if gap:
                marks.append(pytest.mark.xfail(strict=(m, kind, c.metric) not in BORDERLINE, reason=gap))
            params.append(pytest.param(m, kind, c.name, id=f"{m}-{kind}-{c.name}", marks=marks))
    return params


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
    its CSV log. It also shows that the forward excursion (the known gap above) is flown at full authority."""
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
