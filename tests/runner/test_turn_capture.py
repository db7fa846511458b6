"""A fixed-wing line 90° off the aircraft's heading, flown end to end against the embedded SIL: with the
coordinated-turn capture (missions/capture.py) the aircraft banks, turns onto the line and tracks it; with
the capture switched off (``turn_bank_deg = 0``, the paper's reference as is) it can only skid round on its
rudder, flies far through the line and is still off it when the segment ends."""

from __future__ import annotations

import math

import numpy as np
import pytest

from unicontrol_offboard import frames as fr

from .helpers import finish, read_csv, start_fly

MISSION = """\
[mission]
name = "t_fw_turn90_{tag}"
airframe = "agile_fixed_wing"
control_rate_hz = 200.0
[gains]
K_pp = 0.3
K_pd = 0.2
[sil]
seed = 1
wind = "none"
initial = "air:30:9"
[[segment]]
kind = "line"
name = "north"
speed_m_s = 9.0
pitch_deg = 10.2
duration_s = 0.5
[[segment]]
kind = "line"
name = "east"
heading_deg = 90.0
speed_m_s = 9.0
pitch_deg = 10.2
duration_s = 6.0
maneuver = true
turn_bank_deg = {bank}
[[criterion]]
metric = "max_altitude_error_m"
max = 100.0
"""


@pytest.fixture(scope="module")
def flights(tmp_path_factory):
    base = tmp_path_factory.mktemp("turn")
    procs = {}
    for tag, bank in (("capture", 45.0), ("paper", 0.0)):
        m = base / f"{tag}.toml"
        m.write_text(MISSION.format(tag=tag, bank=bank))
        procs[tag] = start_fly(m, "--log-dir", base / tag)
    out = {}
    for tag, p in procs.items():
        res = finish(p)
        assert res.returncode == 0, res.stderr
        _, rows = read_csv(base / tag / "flight.csv")
        t = np.array([float(r["t_s"]) for r in rows])
        q = np.array([[float(r[k]) for k in ("q0", "q1", "q2", "q3")] for r in rows])
        p_i = np.array([[float(r[k]) for k in ("p_n_m", "p_e_m", "p_d_m")] for r in rows])
        man = np.array([r["maneuver"] == "1" for r in rows])
        phase = [r["phase"] for r in rows]
        cross = np.array([float(r["line_cross_m"]) for r in rows])
        out[tag] = dict(t=t, q=q, p=p_i, man=man, phase=phase, cross=cross)
    return out


def _heading_deg(q) -> np.ndarray:
    return np.array([math.degrees(math.atan2(*reversed(fr.to_inertial(tuple(x), (1.0, 0.0, 0.0))[:2]))) for x in q])


def test_capture_banks_onto_the_line_and_tracks_it(flights):
    f = flights["capture"]
    i0 = int(np.argmax(f["man"]))
    roll = np.degrees([fr.euler_from_q(tuple(x))[0] for x in f["q"][i0:]])
    assert roll.max() > 30.0  # a banked (right-wing-down) turn, not a skid
    assert "capture" in f["phase"][i0:] and f["phase"][-1] == "line"  # captured, then ordinary tracking
    head = _heading_deg(f["q"])
    t_rel = f["t"] - f["t"][i0]
    assert np.all(np.abs(head[t_rel > 5.0] - 90.0) < 15.0)
    # on the line at the end: the east line through the segment's start, cross-track = north offset
    assert abs(f["p"][-1, 0] - f["p"][i0, 0]) < 1.5
    assert abs(f["cross"][-1]) == pytest.approx(abs(f["p"][-1, 0] - f["p"][i0, 0]), abs=1e-6)
    assert abs(f["p"][-1, 2] - f["p"][i0, 2]) < 1.5


def test_without_capture_the_paper_reference_overshoots_the_line(flights):
    f, g = flights["paper"], flights["capture"]
    assert "capture" not in f["phase"]
    # skidding round on the rudder with Θ at its limit, it flies far through the line and is still off it
    # when the segment ends; the banked capture swings out by about one turn radius and ends on the line
    cross_paper, cross_capture = np.abs(f["cross"][f["man"]]), np.abs(g["cross"][g["man"]])
    assert cross_paper.max() > 2.0 * cross_capture.max(), (cross_paper.max(), cross_capture.max())
    assert cross_paper[-1] > 5.0 > 1.5 > cross_capture[-1], (cross_paper[-1], cross_capture[-1])
