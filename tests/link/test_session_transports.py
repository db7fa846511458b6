"""The same session over TCP and over a serial pty, and a recorded session replayed offline from its tlog."""

import os
import tty

import pytest

from unicontrol_offboard.link import Session

from .conftest import TEST_RATE_HZ, vehicle_pair
from .fake_vehicle import FakeVehicle, PtyIO, TcpServerIO

ROTATED = dict(p=(10.0, 20.0, -5.0), v_ned=(1.0, 2.0, 3.0), v_body=(2.0, 3.0, 1.0), q=(0.5, 0.5, 0.5, 0.5),
               omega=(0.1, -0.2, 0.3))


def _fly_a_little(session, vehicle):
    session.connect(timeout_s=5.0)
    session.request_streams(TEST_RATE_HZ, check_s=0.3)
    session.arm()
    states = []
    for _ in range(10):
        ev = session.wait_state(1.0)
        session.send_actuators([0.3] * 4)
        states.append(ev.state)
    assert all(s.v_b == pytest.approx((2.0, 3.0, 1.0), abs=1e-6) for s in states)
    assert vehicle.armed


def test_session_over_tcp():
    io = TcpServerIO()
    host, port = io.address
    with FakeVehicle(io, state=ROTATED) as vehicle:
        with Session.open(f"tcp:{host}:{port}") as session:
            _fly_a_little(session, vehicle)


def test_session_over_serial_pty():
    master, slave = os.openpty()
    tty.setraw(slave)  # raw before the peer writes, so that nothing is echoed back to it
    try:
        with FakeVehicle(PtyIO(master), state=ROTATED) as vehicle:
            with Session.open(f"serial:{os.ttyname(slave)}:921600") as session:
                _fly_a_little(session, vehicle)
                assert session.stats.bad_frames == 0
    finally:
        os.close(slave)
        os.close(master)


def test_recorded_session_replays_to_the_same_states(tmp_path):
    tlog = tmp_path / "live.tlog"
    with vehicle_pair(session_kwargs=dict(tlog=str(tlog), latest_only=False), state=ROTATED,
                      default_rates={331: 100.0}) as (session, _):
        session.connect(timeout_s=5.0)
        live = [session.wait_state(1.0) for _ in range(15)]
        session.close()
    replay = Session.open(f"tlog:{tlog}", latest_only=False)
    replay.connect(timeout_s=1.0)
    again = []
    while (ev := replay.wait_state(0.05)) is not None:
        again.append(ev)
    replay.close()
    # offline and exact: the same states with the same vehicle timestamps (the replay may also have the
    # frames that were still in flight when the live session closed)
    assert [(e.state, e.time_us) for e in again[:15]] == [(e.state, e.time_us) for e in live]
