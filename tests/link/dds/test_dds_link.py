"""DdsLink against a scripted PX4 peer in another process (real Cyclone participants on loopback): the flight
procedures, commands and their errors, the failsafes, and the clear failures (no vehicle, v1.14, mismatch)."""

import math
import time

import pytest

from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.link.dds import DdsLink, DdsVehicleTimeout, MessageSetMismatch, UnsupportedVehicle
from unicontrol_offboard.link.errors import CommandTimeout, VehicleTimeout

from .conftest import free_domain, peer

NAN = float("nan")


def _arm_offboard(link, n=4):
    link.connect(timeout_s=10)
    link.request_streams(rate_hz=200, check_s=0.3)
    link.hold_setpoint([0.0] * n, rate_hz=2.5)
    link.arm()
    before = link.latest.time_us
    link.start_offboard([0.0] * n, rate_hz=2.5, wall_clock=False)
    link.hold_setpoint(None)
    return before


def test_flight_close_to_hold_and_disarm(quad):
    with peer("1.16", "--lockstep") as p:
        with DdsLink(f"dds://{p.domain}", quad, control_rate_hz=200) as link:
            before = _arm_offboard(link)
            assert link.vehicle.offboard and link.vehicle.armed and link.vehicle.mode == "OFFBOARD"
            assert link.latest.time_us - before >= 1.1e6  # > 1 s of OffboardControlMode before switching
            for u in ([0.2] * 4, [NAN, 0.1, 0.1, 0.1], [1.5, -0.2, 0.3, 0.3], [0.2] * 4):
                ev = link.wait_state(2.0)
                assert ev is not None and ev.source == "VehicleOdometry"
                link.send_actuators(u)
            assert (link.stats.controls_nonfinite, link.stats.controls_clipped) == (1, 2)
            assert link.vehicle.on_ground
        assert link.close_errors == [] and link.vehicle.mode == "AUTO.LOITER" and not link.vehicle.armed
        stats = p.stop()
    assert stats["bad_motors"] == 0 and stats["motors"] >= 200
    assert stats["last_motor"][:4] == pytest.approx([0.2] * 4) and stats["last_motor"][4:12] == [None] * 8
    assert stats["last_ocm"][1:] == [False, True, False]  # direct_actuator only
    assert stats["thrust"] == stats["motors"] and stats["last_thrust"][2] < 0  # the land detector sees thrust
    cmds = stats["commands_seen"]
    assert [c[:4] for c in cmds] == [[400, 1, 0, 0], [176, 1, 6, 0], [176, 1, 4, 3], [400, 0, 0, 0]]
    assert all(c[4:] == [245, 191, True] for c in cmds)


def test_state_gap_and_offboard_loss(quad):
    with peer("1.16", "--lockstep", "--loss-s", "0.5") as p:
        with DdsLink(f"dds://{p.domain}", quad, control_rate_hz=200) as link:
            _arm_offboard(link)
            for _ in range(5):
                assert link.wait_state(2.0) is not None
                link.send_actuators([0.1] * 4)
            sent = link.stats.actuator_msgs, link.stats.offboard_mode_msgs
            gaps = [link.wait_state(0.1) for _ in range(3)]
            assert None in gaps  # nobody answers a lockstep vehicle: a state gap
            deadline = time.monotonic() + 5
            while link.vehicle.offboard and time.monotonic() < deadline:
                link.wait_state(0.1)
            assert not link.vehicle.offboard and link.vehicle.mode == "POSCTL"  # COM_OBL_RC_ACT 0
            assert (link.stats.actuator_msgs, link.stats.offboard_mode_msgs) == sent  # nothing of its own
        assert link.close_errors == [] and not link.vehicle.armed  # not OFFBOARD any more: landed → disarmed
        stats = p.stop()
    assert stats["commands_seen"][-1][:2] == [400, 0.0] and [176, 1.0, 4.0, 3.0] not in [c[:4] for c in stats["commands_seen"]]


def test_hold_refused_then_land_and_nan_states(quad):
    with peer("1.15", "--deny-loiter", "--nan-after", "300") as p:
        with DdsLink(f"dds://{p.domain}?px4=1.15", quad) as link:
            _arm_offboard(link)
            assert link.stats.states_nonfinite == 0
            deadline, ev = time.monotonic() + 6, None
            while (ev is None or not math.isnan(ev.state.p_i[0])) and time.monotonic() < deadline:
                ev = link.wait_state(0.5)
                link.send_actuators([0.1] * 4)  # keep the vehicle in OFFBOARD
            assert ev is not None and math.isnan(ev.state.p_i[0]) and link.stats.states_nonfinite > 0
        assert link.vehicle.mode == "AUTO.LAND" and link.close_errors == []
        stats = p.stop()
    assert [176, 1.0, 4.0, 6.0] in [c[:4] for c in stats["commands_seen"]]


def test_silent_vehicle_command_timeout(quad):
    with peer("1.16", "--silent") as p:
        with DdsLink(f"dds://{p.domain}", quad) as link:
            link.connect(timeout_s=10)
            t0 = time.monotonic()
            with pytest.raises(CommandTimeout) as exc:
                link.commands.command(400, 1, timeout_s=0.1, retries=2)
            assert exc.value.attempts == 3 and time.monotonic() - t0 < 3
        assert p.stop()["commands"] == 3


def test_no_vehicle_names_domain_namespace_topics_and_causes(quad):
    domain = free_domain()
    with DdsLink(f"dds://{domain}/uav_7", quad) as link:
        t0 = time.monotonic()
        with pytest.raises(DdsVehicleTimeout) as exc:
            link.connect(timeout_s=1.0)
        assert time.monotonic() - t0 < 5
    text = str(exc.value)
    assert isinstance(exc.value, VehicleTimeout) and link.url in text
    for part in (f"domain {domain}", "uav_7", "rt/uav_7/fmu/out/vehicle_status_v1", "rt/uav_7/fmu/out/vehicle_odometry",
                 "Agent", "UXRCE_DDS_CFG"):
        assert part in text, (part, text)


def test_v1_14_refused_before_arming(quad):
    with peer("1.14") as p:
        with DdsLink(f"dds://{p.domain}", quad) as link:
            with pytest.raises(UnsupportedVehicle) as exc:
                link.connect(timeout_s=10)
        assert "1.14" in str(exc.value) and "v1.15" in str(exc.value)
        assert p.stop()["commands"] == 0


def test_message_set_mismatch_is_said(quad):
    with peer("1.18") as p:
        with DdsLink(f"dds://{p.domain}?px4=1.16", quad) as link:
            with pytest.raises(MessageSetMismatch) as exc:
                link.connect(timeout_s=10)
        assert "1.18" in str(exc.value) and "1.16" in str(exc.value)
        p.stop()


def test_url_says_v1_14_refused_at_once(quad):
    with pytest.raises(UnsupportedVehicle, match="v1.15"):
        DdsLink("dds://0?px4=1.14", quad)
