"""The listening session keeps its vehicle (issue 12): another local process that writes garbage and valid
MAVLink 2 frames to the session's port — a forged HEARTBEAT and ODOMETRY of system 1, a STATUSTEXT — from
another address neither takes the peer over nor reaches the session; its datagrams are dropped and counted."""

from __future__ import annotations

import time

from pymavlink.dialects.v20 import common as mavlink

from tests.mavio.spoofer import Spoofer

from .conftest import vehicle_pair

M = mavlink
ODOMETRY = M.MAVLINK_MSG_ID_ODOMETRY
NAN21 = [float("nan")] + [0.0] * 20
LAND = (4 << 16) | (6 << 24)


def _spoofer(target) -> Spoofer:
    """Garbage, and frames forged as system 1's autopilot (the vehicle's ids): an armed HEARTBEAT in AUTO.LAND,
    an ODOMETRY elsewhere, a STATUSTEXT."""
    mav = M.MAVLink(None, 1, 1)
    armed = M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | M.MAV_MODE_FLAG_SAFETY_ARMED
    return Spoofer(target, [
        M.MAVLink_heartbeat_message(M.MAV_TYPE_QUADROTOR, M.MAV_AUTOPILOT_PX4, armed, LAND, 4, 3).pack(mav),
        M.MAVLink_odometry_message(1, M.MAV_FRAME_LOCAL_NED, M.MAV_FRAME_BODY_FRD, 99.0, 99.0, 99.0,
                                   [1.0, 0, 0, 0], 0, 0, 0, 0, 0, 0, NAN21, NAN21, 0, 0, 0).pack(mav),
        M.MAVLink_statustext_message(M.MAV_SEVERITY_CRITICAL, b"spoofed", 0, 0).pack(mav),
    ])


def test_a_spoofer_on_another_address_neither_takes_the_peer_over_nor_feeds_the_session():
    with vehicle_pair(default_rates={ODOMETRY: 100.0}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        vehicle_address = session.transport.peer
        spoofer = _spoofer(session.transport.local_address)
        spoofer.start()
        try:
            positions, modes = set(), set()
            for _ in range(60):
                ev = session.wait_state(1.0)
                assert ev is not None, "the vehicle's state stream stopped"
                positions.add(ev.state.p_i)
                modes.add((session.vehicle.mode, session.vehicle.armed))
            assert spoofer.sent > 50
        finally:
            spoofer.stop()
        assert positions == {(1.0, 2.0, -3.0)}, "a forged ODOMETRY reached the session"
        assert modes == {("POSCTL", False)}, "a forged HEARTBEAT reached the session"
        assert not any("spoofed" in t.text for t in session.vehicle_texts)
        assert session.transport.peer == vehicle_address
        before = len(vehicle.received_of("HEARTBEAT"))
        session.send_heartbeat()  # our own messages still go to the vehicle
        deadline = time.monotonic() + 2.0
        while len(vehicle.received_of("HEARTBEAT")) == before and time.monotonic() < deadline:
            time.sleep(0.01)
        assert len(vehicle.received_of("HEARTBEAT")) > before
        assert session.stats.bad_frames == 0 and session.stats.foreign_frames == 0  # none of it got that far
        assert session.transport.stats.foreign_datagrams >= 50
