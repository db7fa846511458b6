"""The software Pixhawk keeps its UDP partner (issue 12): while another local process writes garbage, a GCS
HEARTBEAT, a forced disarm and a mode change to the Pixhawk's port, the real client — an offboard ``Session``
flying it in lockstep — keeps receiving HEARTBEAT and its state stream, its offboard stream keeps the vehicle
in OFFBOARD, and nothing of the other process reaches the Pixhawk (dropped and counted). Both directions of
the link: the Pixhawk sending to the client (``--mavlink udpout``, the SIL's) and listening (``udpin``)."""

from __future__ import annotations

import json
import signal

import pytest
from pymavlink.dialects.v20 import common as mavlink

from tests.mavio.spoofer import Spoofer
from tests.plant.mav_peer import start_plant, stop_plant
from unicontrol_offboard.link import Session

M = mavlink
IDLE = [0.0] * 4


def _spoofer(target) -> Spoofer:
    """Garbage, and valid MAVLink 2 frames from system 255: a GCS HEARTBEAT, a forced disarm, DO_SET_MODE
    AUTO.LOITER."""
    mav = M.MAVLink(None, 255, 190)
    return Spoofer(target, [
        M.MAVLink_heartbeat_message(M.MAV_TYPE_GCS, M.MAV_AUTOPILOT_INVALID, 0, 0, 4, 3).pack(mav),
        M.MAVLink_command_long_message(1, 1, M.MAV_CMD_COMPONENT_ARM_DISARM, 0, 0, 21196, 0, 0, 0, 0, 0).pack(mav),
        M.MAVLink_command_long_message(1, 1, M.MAV_CMD_DO_SET_MODE, 0, 1, 4, 3, 0, 0, 0, 0).pack(mav),
    ])


def _plant(url):
    return start_plant("--airframe", "quadrotor", "--mavlink", url, "--gcs", "none", "--quiet", "--seed", "1")


@pytest.mark.parametrize("pixhawk_side", ["udpout", "udpin"])
def test_a_local_spoofer_neither_steals_the_link_nor_reaches_the_pixhawk(pixhawk_side):
    if pixhawk_side == "udpout":  # the SIL's: the Pixhawk sends to the listening offboard computer
        session = Session.open("udpin:127.0.0.1:0")
        proc, ready = _plant(f"udpout:127.0.0.1:{session.transport.local_address[1]}")
    else:  # the Pixhawk listens; the offboard computer's first frame makes it the partner
        proc, ready = _plant("udpin:127.0.0.1:0")
        session = Session.open(f"udpout:127.0.0.1:{ready['mavlink_local_port']}")
    spoofer = _spoofer(("127.0.0.1", int(ready["mavlink_local_port"])))
    try:
        with session:
            session.connect(timeout_s=20.0)
            session.request_streams(200.0, check_s=0.3)
            session.hold_setpoint(IDLE)
            session.arm()
            session.start_offboard(IDLE)
            session.hold_setpoint(None)
            spoofer.start()
            beats = []
            for half in range(2):  # 2 x 1.25 s of simulation, one actuator message per state (lockstep)
                start = session.stats.heartbeats_in
                for period in range(250):
                    ev = session.wait_state(2.0)
                    assert ev is not None, f"the state stream stopped at period {period} ({spoofer.sent} spoofed)"
                    session.send_actuators(IDLE)
                beats.append(session.stats.heartbeats_in - start)
            assert min(beats) >= 1, f"HEARTBEAT stopped coming: {beats} per 1.25 s"
            assert session.vehicle.mode == "OFFBOARD" and session.vehicle.armed
            assert spoofer.sent > 100
    finally:
        spoofer.stop()
        rc, out, err = stop_plant(proc, signal.SIGTERM)
    stats = json.loads([line for line in out.splitlines() if line.startswith("STATS ")][-1][6:])
    assert rc == 0, err
    assert stats["failsafes"] == 0 and stats["setpoints_applied"] >= 500
    link = stats["link0"]
    assert link["bad_frames"] == 0 and link["crc_errors"] == 0  # the spoofer's garbage never reached the parser
    assert link["foreign_datagrams"] >= 100 and link["partners"] == (1 if pixhawk_side == "udpin" else 0)
