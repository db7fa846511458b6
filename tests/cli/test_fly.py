"""``unicontrol fly`` against the embedded software HIL (software Pixhawk + JSBSim, lockstep over loopback UDP),
as a user runs it: a real subprocess that starts the real plant.

Two short hover flights are flown side by side (two ``fly`` processes at once, each with its own plant on
free ports): one whose criterion passes (exit 0) and one whose criterion cannot pass
(``max_position_error_m`` ≤ 0, exit 1). The tests below read what each left behind.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from ..runner.helpers import finish, read_csv, read_report, read_tlog, start_fly, write_mission

CONTROL_RATE_HZ = 200.0
HOVER_S = 1.5

REPORT_KEYS = {"mission": str, "airframe": str, "completed": bool, "passed": bool, "sim_time_s": float,
               "wall_time_s": float, "realtime_factor": float, "control_rate_hz": float, "latency_us": dict,
               "metrics": dict, "criteria": list}


@pytest.fixture(scope="module")
def flights(tmp_path_factory):
    base = tmp_path_factory.mktemp("sil")
    good = write_mission(base / "good.toml", name="t_hover_pass", duration_s=HOVER_S, position_max_m=2.0)
    bad = write_mission(base / "bad.toml", name="t_hover_fail", duration_s=HOVER_S, position_max_m=0.0)
    dirs = {"pass": base / "pass", "fail": base / "fail"}
    procs = {"pass": start_fly(good, "--log-dir", dirs["pass"], "--plot", "--report", base / "extra" / "r.json"),
             "fail": start_fly(bad, "--log-dir", dirs["fail"])}
    done = {k: finish(p) for k, p in procs.items()}
    return {k: (done[k], dirs[k]) for k in procs} | {"extra_report": base / "extra" / "r.json"}


def test_flight_whose_criteria_pass_exits_0(flights):
    proc, out = flights["pass"]
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    r = read_report(out)
    assert r["completed"] is True and r["passed"] is True and r["abort_reason"] is None
    assert [c["passed"] for c in r["criteria"]] == [True]
    assert "PASSED" in proc.stdout  # the summary table
    extra = flights["extra_report"]  # --report PATH: the same report there as well
    assert json.loads(extra.read_text(encoding="utf-8")) == r


def test_flight_whose_criterion_cannot_pass_exits_1(flights):
    proc, out = flights["fail"]
    assert proc.returncode == 1, proc.stderr
    r = read_report(out)
    assert r["completed"] is True  # it flew to the end ...
    assert r["passed"] is False  # ... but a position error of exactly 0 m is out of reach
    (c,) = r["criteria"]
    assert c["name"] == "max_position_error_m" and c["limit"] == 0.0 and c["passed"] is False
    assert c["value"] > 0.0


@pytest.mark.parametrize("which", ["pass", "fail"])
def test_report_has_the_issue_keys_with_their_types(flights, which):
    _, out = flights[which]
    r = read_report(out)
    for key, typ in REPORT_KEYS.items():
        assert key in r, key
        assert isinstance(r[key], typ) and not (typ is float and isinstance(r[key], bool)), (key, r[key])
    assert r["airframe"] == "quadrotor" and r["mission"] == f"t_hover_{which}"
    assert r["realtime_factor"] > 0.0 and r["wall_time_s"] > 0.0
    assert r["sim_time_s"] == pytest.approx(HOVER_S, abs=0.05)
    assert r["control_rate_hz"] == pytest.approx(CONTROL_RATE_HZ, rel=0.02)
    lat = r["latency_us"]
    assert isinstance(lat["p50"], float) and isinstance(lat["p99"], float)
    assert 0.0 < lat["p50"] <= lat["p99"]
    assert r["criteria"], "the mission has one criterion"
    for c in r["criteria"]:
        assert isinstance(c["name"], str) and isinstance(c["value"], float)
        assert isinstance(c["limit"], float) and isinstance(c["passed"], bool)
    m = r["metrics"]
    for k in ("max_position_error_m", "final_position_error_m", "altitude_drop_m", "maneuver_duration_s"):
        assert isinstance(m[k], float) and math.isfinite(m[k]), k
    assert set(m["max_euler_error_deg"]) == {"roll", "pitch", "yaw"}


@pytest.mark.parametrize("which", ["pass", "fail"])
def test_report_names_the_files_the_flight_left(flights, which):
    _, out = flights[which]
    o = read_report(out)["outputs"]
    assert Path(o["log"]) == out / "flight.csv" and Path(o["tlog"]) == out / "flight.tlog"
    assert Path(o["report"]) == out / "report.json" and Path(o["plant_log"]) == out / "plant.log"
    for key in ("log", "tlog", "report", "plant_log"):
        assert Path(o[key]).is_file(), key
    if which == "pass":  # flown with --plot: the figures, each there (written after the report's first version)
        assert sorted(Path(p).name for p in o["plots"]) == ["actuators.png", "attitude.png", "position.png"]
        assert all(Path(p).is_file() and Path(p).parent == out for p in o["plots"])
    else:
        assert o["plots"] == []


def test_two_flights_side_by_side_used_their_own_ports(flights):
    ports = []
    for which in ("pass", "fail"):
        proc, out = flights[which]
        r = read_report(out)
        assert r["completed"] is True, (which, r["abort_reason"], proc.stderr)
        cmd = r["sil"]["plant_command"]
        ports.append(int(re.search(r"--mavlink udpout:127\.0\.0\.1:(\d+)", cmd).group(1)))
    assert ports[0] != ports[1]


def test_csv_one_row_per_control_step_at_the_control_rate(flights):
    _, out = flights["pass"]
    header, rows = read_csv(out / "flight.csv")
    r = read_report(out)
    assert len(rows) == r["control_steps"] > 0
    assert len(rows) == pytest.approx(HOVER_S * CONTROL_RATE_HZ, abs=3)
    needed = ["t_s", "dt_s", "segment", "phase",
              "p_n_m", "p_e_m", "p_d_m", "v_x_m_s", "v_y_m_s", "v_z_m_s", "q0", "q1", "q2", "q3",
              "w_x_rad_s", "w_y_rad_s", "w_z_rad_s",  # state
              "ref_p_n_m", "ref_p_e_m", "ref_p_d_m", "ref_q0", "ref_q1", "ref_q2", "ref_q3",
              "ref_v_x_m_s", "ref_w_x_rad_s", "position_control",  # reference
              "aug_q0", "aug_q1", "aug_q2", "aug_q3",  # augmented reference
              "theta_x_rad", "theta_y_rad", "theta_z_rad",  # Θ
              "f_c_n", "m_c_x_nm", "m_c_y_nm", "m_c_z_nm", "saturated", "latency_us"]
    missing = [c for c in needed if c not in header]
    assert not missing, missing
    motors = [c[2:] for c in header if c.startswith("u_")]
    assert len(motors) == 4  # the quadrotor's four motors
    for n in motors:
        assert f"act_{n}" in header and f"sat_{n}" in header
    # control-rate timestamps: consecutive rows 5 ms apart. In lockstep each state is answered, but a
    # setpoint sent twice for one state before the flight (held setpoint + answer) steps the plant twice, and
    # the runner then takes the newer of two queued states once: a single 10 ms step (reported to the lead).
    period = 1.0 / CONTROL_RATE_HZ
    t = [float(row["t_s"]) for row in rows]
    dts = [b - a for a, b in zip(t, t[1:])]
    assert all(d > 0 and abs(d / period - round(d / period)) < 0.02 for d in dts), sorted({round(d, 6) for d in dts})
    assert sum(abs(d - period) > 1e-4 for d in dts) <= 1, sorted(round(d, 6) for d in dts if abs(d - period) > 1e-4)
    assert [float(row["dt_s"]) for row in rows[1:]] == pytest.approx(dts, abs=1e-5)  # dt is the states' own
    for row in rows:
        values = [float(row[c]) for c in header if c not in ("phase", "line_cross_m")]
        assert all(math.isfinite(v) for v in values)
        assert math.isnan(float(row["line_cross_m"]))  # a hover has no line: "not applicable", never a 0
        for n in motors:
            assert 0.0 <= float(row[f"u_{n}"]) <= 1.0
            assert float(row[f"act_{n}"]) > 0.0  # physical motor speed (RPM) of a hovering quadrotor
            assert row[f"sat_{n}"] in ("0", "1")
        assert abs(math.hypot(*(float(row[f"aug_q{i}"]) for i in range(4))) - 1.0) < 1e-6
    # a hovering quadrotor needs about its weight in thrust: f_c is positive and of the order of m g
    f_c = sorted(float(row["f_c_n"]) for row in rows)
    assert f_c[len(f_c) // 2] > 1.0


def test_tlog_holds_both_directions_and_the_mode_commands(flights):
    _, out = flights["pass"]
    msgs = read_tlog(out / "flight.tlog")
    ours = [m for m in msgs if m.get_srcSystem() == 245]
    vehicle = [m for m in msgs if m.get_srcSystem() == 1]
    assert sum(m.get_type() == "SET_ACTUATOR_CONTROL_TARGET" for m in ours) >= HOVER_S * CONTROL_RATE_HZ * 0.9
    assert sum(m.get_type() == "ODOMETRY" for m in vehicle) >= HOVER_S * CONTROL_RATE_HZ * 0.9
    cmds = [m for m in ours if m.get_type() == "COMMAND_LONG"]
    arm = [i for i, m in enumerate(cmds) if m.command == 400 and m.param1 == 1.0]
    offboard = [i for i, m in enumerate(cmds) if m.command == 176 and int(m.param2) == 6]
    loiter = [i for i, m in enumerate(cmds) if m.command == 176 and (int(m.param2), int(m.param3)) == (4, 3)]
    assert arm and offboard and loiter, [(m.command, m.param1, m.param2, m.param3) for m in cmds]
    assert arm[0] < offboard[0] < loiter[-1]
    assert loiter[-1] > max(i for i, m in enumerate(cmds) if m.command == 176 and int(m.param2) == 6)
    # the vehicle's HEARTBEATs confirm OFFBOARD (custom_mode main 6) during the flight, Hold at the end
    modes = [(m.custom_mode >> 16) & 0xFF for m in vehicle if m.get_type() == "HEARTBEAT"]
    assert 6 in modes and modes[-1] == 4
    # every actuator message we sent is finite, normalised, motors in [0, 1]
    for m in ours:
        if m.get_type() == "SET_ACTUATOR_CONTROL_TARGET":
            assert all(math.isfinite(c) for c in m.controls) and all(0.0 <= c <= 1.0 for c in m.controls[:4])


def test_plot_writes_three_pngs(flights):
    _, out = flights["pass"]
    for name in ("position.png", "attitude.png", "actuators.png"):
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000, name
    _, out_fail = flights["fail"]
    assert not (out_fail / "position.png").exists()  # no --plot, no figures


def test_offboard_refused_by_the_vehicle_is_explained_and_nothing_flies(tmp_path):
    """The SIL plant as a PX4 <= v1.13 without MAV_FWDEXTSP = 1: it drops our actuator messages, so it refuses
    OFFBOARD ("Switching to Offboard is currently not available"). ``fly`` stops there — exit 1, the vehicle
    disarmed again on the ground — and the error and the report say what the vehicle said and what to check."""
    mission = write_mission(tmp_path / "m.toml", initial="ground")
    out = tmp_path / "out"
    proc = finish(start_fly(mission, "--log-dir", out, "--plant-set", "MAV_FWDEXTSP=0"))
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert "Switching to Offboard is currently not available" in proc.stderr and "MAV_FWDEXTSP=1" in proc.stderr
    assert "vehicle critical: Switching to Offboard" in proc.stderr  # printed as the vehicle said it
    r = read_report(out)
    assert r["completed"] is False and r["control_steps"] == 0
    assert "MAV_CMD_DO_SET_MODE" in r["abort_reason"] and "v1.14" in r["abort_reason"]
    said = [(m["severity"], m["text"]) for m in r["vehicle_messages"]]
    assert ("CRITICAL", "Switching to Offboard is currently not available") in said
    assert ("WARNING", "Actuator setpoint ignored: MAV_FWDEXTSP=0") in said
    plant_log = (out / "plant.log").read_text()
    assert "Disarmed by command" in plant_log and '"setpoints_applied": 0' in plant_log
