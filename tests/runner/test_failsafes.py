"""The runner's failsafes (issue #4 §2), ``fly --connect`` against a PX4-like test vehicle on a real loopback
UDP socket (:mod:`tests.runner.peer`) that misbehaves on purpose: the state stream stops, the state turns
NaN, the operator interrupts, or nobody is there to confirm arming."""

from __future__ import annotations

import json
import math
import signal

import pytest

from .helpers import finish, read_csv, read_report, read_tlog, run_fly, start_fly, write_mission
from .peer import MAIN_OFFBOARD, FaultyVehicle

LONG_S = 30.0  # the mission would run this long: every fault below must cut it short


@pytest.fixture
def vehicle(request):
    v = FaultyVehicle(**getattr(request, "param", {})).start()
    yield v
    v.stop()


def fly_against(vehicle, tmp_path, *extra, duration_s=LONG_S):
    mission = write_mission(tmp_path / "m.toml", duration_s=duration_s)
    return (mission, tmp_path / "out", ["--connect", f"udpout:127.0.0.1:{vehicle.port}", "--timeout", "10",
                                        "--log-dir", tmp_path / "out", *extra])


def assert_logs_readable(out, min_rows=1):
    header, rows = read_csv(out / "flight.csv")
    assert "t_s" in header and len(rows) >= min_rows
    assert all(math.isfinite(float(r["t_s"])) for r in rows)  # every row complete (flushed, not cut)
    msgs = read_tlog(out / "flight.tlog")
    assert any(m.get_type() == "SET_ACTUATOR_CONTROL_TARGET" for m in msgs)
    return rows, msgs


def test_connect_flies_a_short_mission_against_the_test_vehicle(vehicle, tmp_path):
    mission, out, args = fly_against(vehicle, tmp_path, "--yes", duration_s=1.0)
    proc = run_fly(mission, *args)
    assert proc.returncode == 0, proc.stderr
    r = read_report(out)
    assert r["completed"] is True and r["passed"] is True
    assert r["link"].startswith("udpout:127.0.0.1:")
    assert "sil" not in r  # no embedded plant with --connect
    assert vehicle.arm_commands() and vehicle.mode_commands()[-1] == (4, 3)


@pytest.mark.parametrize("vehicle", [dict(fault="gap", fault_after_s=0.5)], indirect=True)
def test_state_stream_gap_aborts_and_flushes_the_logs(vehicle, tmp_path):
    mission, out, args = fly_against(vehicle, tmp_path, "--yes")
    proc = run_fly(mission, *args)
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr
    assert vehicle.fault_since is not None, "the gap never started"
    r = read_report(out)
    assert r["completed"] is False and r["passed"] is False
    assert "gap" in r["abort_reason"] and "100 ms" in r["abort_reason"]
    assert r["sim_time_s"] < LONG_S / 2
    rows, _ = assert_logs_readable(out, min_rows=50)  # ~0.5 s at 200 Hz before the gap
    assert len(rows) == r["control_steps"]
    # it stopped commanding: after the last state, at most the answer to that state was still on its way
    assert len(vehicle.actuator_controls()) - vehicle.actuator_msgs_at_fault <= 2
    assert vehicle.mode_commands()[-1] == (4, 3)  # and left offboard


@pytest.mark.parametrize("vehicle", [dict(fault="mode", fault_after_s=0.5)], indirect=True)
def test_vehicle_leaving_offboard_stops_the_commands_at_once(vehicle, tmp_path):
    """A pilot's takeover (the vehicle's HEARTBEAT leaves OFFBOARD by itself): the runner stops commanding —
    it neither fights the pilot nor, on PX4, hands the vehicle back to OFFBOARD — and says why, exit 1."""
    mission, out, args = fly_against(vehicle, tmp_path, "--yes")
    proc = run_fly(mission, *args)
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert vehicle.fault_since is not None, "the vehicle never left offboard"
    r = read_report(out)
    assert r["completed"] is False and r["abort_reason"] == "the vehicle left OFFBOARD: now POSCTL"
    assert r["sim_time_s"] < LONG_S / 2
    assert_logs_readable(out, min_rows=50)
    # stopped within a few heartbeat periods (20 Hz; states at 100 Hz), not the 30 s the mission had left, and
    # no mode command after it: the pilot has the vehicle now
    assert len(vehicle.actuator_controls()) - vehicle.actuator_msgs_at_fault <= 30
    assert vehicle.mode_commands()[-1] == (6, 0) and vehicle.main_mode == 3


@pytest.mark.parametrize("vehicle", [dict(fault="nan", fault_after_s=0.5)], indirect=True)
def test_nan_state_sends_the_safe_output_and_aborts(vehicle, tmp_path):
    mission, out, args = fly_against(vehicle, tmp_path, "--yes")
    proc = run_fly(mission, *args)
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr
    assert vehicle.fault_since is not None, "no NaN was sent"
    r = read_report(out)
    assert r["completed"] is False and "non-finite" in r["abort_reason"]
    controls = vehicle.actuator_controls()
    assert controls, "the vehicle received no actuator message"
    assert all(math.isfinite(c) for u in controls for c in u), "a NaN reached the vehicle"
    assert controls[-1] == [0.0] * 8  # the last word was the safe output: all motors at 0
    flown = [u for u in controls if any(c > 0.0 for c in u)]
    assert flown, "it never commanded thrust before the fault (the test would prove nothing)"
    assert_logs_readable(out, min_rows=50)
    assert vehicle.mode_commands()[-1] == (4, 3)


@pytest.mark.parametrize("sig, code, name", [(signal.SIGINT, 130, "SIGINT"), (signal.SIGTERM, 143, "SIGTERM")])
def test_signal_leaves_offboard_and_writes_the_report(vehicle, tmp_path, sig, code, name):
    mission, out, args = fly_against(vehicle, tmp_path, "--yes")
    proc = start_fly(mission, *args)
    try:
        assert vehicle.wait_for(lambda: vehicle.offboard_for() > 0.6, 60.0), "the flight never started"
        proc.send_signal(sig)
    finally:
        done = finish(proc)
    assert done.returncode == code, done.stderr  # 128 + signal: "interrupted", not "criteria failed"
    assert "Traceback" not in done.stderr
    assert vehicle.mode_commands()[-1] == (4, 3)  # DO_SET_MODE AUTO.LOITER (Hold)
    assert vehicle.main_mode == 4
    r = read_report(out)
    assert r["completed"] is False and r["abort_reason"] == f"interrupted ({name})"
    rows, msgs = assert_logs_readable(out, min_rows=50)  # ~0.6 s at 200 Hz were flown
    # the report knows the partial flight (a signal between a step's send and its log line: one step apart) ...
    assert abs(len(rows) - r["control_steps"]) <= 1
    assert r["sim_time_s"] > 0.2 and 0.0 < r["latency_us"]["p50"] <= r["latency_us"]["p99"]  # ... and its numbers
    # the tlog was closed after leaving offboard: it holds the Hold command
    assert any(m.get_type() == "COMMAND_LONG" and m.command == 176 and int(m.param2) == 4 for m in msgs)


def test_connect_without_yes_and_without_a_terminal_refuses_to_arm(vehicle, tmp_path):
    report_path = tmp_path / "asked" / "report.json"
    mission, out, args = fly_against(vehicle, tmp_path, "--report", report_path)
    proc = run_fly(mission, *args)  # stdin is /dev/null: no terminal to ask on
    assert proc.returncode == 1
    # a report was asked for: it is written, and says that nothing was flown and why
    asked = json.loads(report_path.read_text(encoding="utf-8"))
    assert asked == read_report(out)
    assert asked["completed"] is False and asked["passed"] is False
    assert asked["abort_reason"] == "not confirmed" and asked["control_steps"] == 0
    assert asked["criteria"] and not any(c["passed"] for c in asked["criteria"])
    assert "--yes" in proc.stderr and "Traceback" not in proc.stderr
    assert vehicle.command_longs(), "it never talked to the vehicle (the test would prove nothing)"
    assert not vehicle.arm_commands() and not vehicle.armed
    assert MAIN_OFFBOARD not in [main for main, _ in vehicle.mode_commands()]
    assert not any(any(c > 0.0 for c in u) for u in vehicle.actuator_controls())
