"""``fly`` / ``sweep --gain [SEGMENT:]NAME=VALUE``: controller gains from the command line.

The override rules are checked on loaded missions (no flight); one SIL flight checks that an override
reaches the controller — with both position gains zero in one segment, the position controller's
augmentation Θ (Eq. 6) is exactly zero there and only there — and that the report records what flew.
"""

from __future__ import annotations

import math

import pytest

from unicontrol_offboard.missions.loader import GainOverrideError, MissionError, load_mission, override_gains

from .helpers import read_csv, read_report, run_fly, write_mission


def test_mission_wide_override_replaces_segment_values_too():
    m = load_mission("fw_rolling_harrier")
    assert m.segments[1].gains["K_pp"] == 0.2  # the harrier segment sets its own K_pp
    o = override_gains(m, ["K_pp=0.3"])
    assert o.gains["K_pp"] == 0.3
    assert "K_pp" not in o.segments[1].gains  # the whole flight flies 0.3, the harrier too
    assert o.segments[1].gains["K_pd"] == m.segments[1].gains["K_pd"] > 0  # its other own gains stay
    assert m.segments[1].gains["K_pp"] == 0.2 and "K_pp" not in m.gains  # the loaded mission is unchanged


def test_segment_override_touches_that_segment_only():
    m = load_mission("fw_rolling_harrier")
    o = override_gains(m, ["harrier:K_ad=14", "K_ad=9", "harrier:K_ap=200,200,100"])
    by_name = {s.name: s for s in o.segments}
    assert by_name["harrier"].gains["K_ad"] == 14.0  # segment items win over mission-wide ones, in any order
    assert by_name["harrier"].gains["K_ap"] == [200.0, 200.0, 100.0]
    assert o.gains["K_ad"] == 9.0 and "K_ad" not in by_name["level"].gains
    assert by_name["level"] is m.segments[0]  # untouched segments are the loaded ones


@pytest.mark.parametrize("item, words", [
    ("K_pp", "expected NAME=VALUE"),
    ("K_xx=1", "unknown gain"),
    ("K_pp=abc", "not a number"),
    ("K_pp=-0.1", "not negative"),
    ("K_pp=nan", "finite"),
    ("K_pp=1,2,3", "expected one value"),
    ("K_ap=1,2", "one value or three"),
    ("nosuch:K_pp=1", "no segment 'nosuch'"),
])
def test_bad_override_is_named(item, words):
    with pytest.raises(GainOverrideError) as exc:
        override_gains(load_mission("fw_rolling_harrier"), [item])
    assert words in str(exc.value)


def test_negative_gain_in_a_mission_file_names_the_key(tmp_path):
    path = write_mission(tmp_path / "neg.toml", extra_segment="gains = { K_pd = -0.1 }")
    with pytest.raises(MissionError) as exc:
        load_mission(path)
    assert exc.value.key == "segment[0].gains.K_pd" and "negative" in exc.value.problem


def test_bad_gain_on_the_command_line_exits_2_before_flying(tmp_path):
    proc = run_fly(write_mission(tmp_path / "m.toml"), "--gain", "hover:K_zz=1", "--log-dir", tmp_path / "out")
    assert proc.returncode == 2
    assert "--gain K_zz: unknown gain" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "out" / "flight.csv").exists()  # refused before a plant was started


def test_segment_override_reaches_the_controller(tmp_path):
    second = '\n[[segment]]\nkind = "hover"\nname = "still"\nduration_s = 1.0\n'
    mission = write_mission(tmp_path / "two.toml", name="t_two_holds", duration_s=1.0, extra_segment=second)
    out = tmp_path / "out"
    proc = run_fly(mission, "--log-dir", out, "--gain", "still:K_pp=0", "--gain", "still:K_pd=0")
    assert proc.returncode == 0, proc.stderr
    assert "gains from the command line: still:K_pp=0 still:K_pd=0" in proc.stderr  # said before arming
    _, rows = read_csv(out / "flight.csv")
    theta = {0: [], 1: []}
    for r in rows:
        theta[int(r["segment"])].append(max(abs(float(r[k])) for k in ("theta_x_rad", "theta_y_rad", "theta_z_rad")))
    # segment 0 flies the airframe's gains: the sensor noise alone gives a non-zero augmentation
    assert len(theta[0]) > 100 and max(theta[0]) > 1e-4
    # segment 1 with K_pp = K_pd = 0 (and no position integral): Θ = f̂ × 0 = 0 at every step
    assert len(theta[1]) > 100 and max(theta[1]) == 0.0
    g = read_report(out)["gains"]
    assert g["segments"] == {"still": {"K_pp": 0.0, "K_pd": 0.0}} and g["mission"] == {}
    assert g["overrides"] == ["still:K_pp=0", "still:K_pd=0"] and g["airframe"] == "quadrotor"
    assert all(math.isfinite(float(r["f_c_n"])) for r in rows)


def test_gains_outside_sect_3_4_are_warned_about_before_arming():
    """K_pd 1.0 with the quadrotor's K_pp 0.08: 4 K_pp m / K_pd² = 0.33 < f_c,max = 29 N — the position condition
    of Sect. 3.4 fails for that segment (a warning: the condition is sufficient, not necessary); the mission's
    own gains meet every condition, so its flights warn about nothing."""
    from unicontrol_offboard.airframe import load_airframe
    from unicontrol_offboard.runner.preflight import gain_warnings

    m = load_mission("quad_hover")
    af = load_airframe(m.airframe)
    assert gain_warnings(m, af) == []
    (w,) = gain_warnings(override_gains(m, ["hover:K_pd=1.0"]), af)
    assert w.startswith("segment hover: Sect. 3.4 position condition") and "does not hold" in w
    assert len(gain_warnings(override_gains(m, ["K_pd=1.0"]), af)) == 1 + sum(1 for s in m.segments if s.gains)


def test_warning_is_printed_and_reported(tmp_path):
    out = tmp_path / "out"
    proc = run_fly(write_mission(tmp_path / "m.toml", duration_s=0.5), "--log-dir", out, "--gain", "K_ap=0")
    warned = [ln for ln in proc.stderr.splitlines() if ln.startswith("warning: ")]
    assert any(ln.startswith("warning: the mission: Sect. 3.4 attitude_p condition") for ln in warned), proc.stderr
    assert proc.stderr.index(warned[-1]) < proc.stderr.index("armed, OFFBOARD")  # said before arming
    assert read_report(out)["gains"]["warnings"] == [ln.removeprefix("warning: ") for ln in warned]
