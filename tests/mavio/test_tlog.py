"""Tlogs written by the link are read back by pymavlink's own reader; a tlog replays through a transport."""

from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mavlink

from mavio import TlogWriter, TransportError, iter_tlog, open_transport, parse_url
from unicontrol_offboard.link import Session

TX = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
NAN21 = [float("nan")] + [0.0] * 20


def _frames():
    yield bytes(mavlink.MAVLink_heartbeat_message(2, 12, 0, 6 << 16, 3, 3).pack(TX))
    for i in range(5):
        yield bytes(mavlink.MAVLink_odometry_message(1000 * (i + 1), 1, 12, float(i), 0, 0, [1, 0, 0, 0],
                                                     0, 0, 0, 0, 0, 0, NAN21, NAN21, 0, 0, 0).pack(TX))


def test_written_tlog_reads_in_pymavlink(tmp_path):
    path = tmp_path / "a.tlog"
    w = TlogWriter(path)
    t0 = 1_700_000_000_000_000
    for i, f in enumerate(_frames()):
        w.write(f, t0 + i * 1000)
    w.close()
    log = mavutil.mavlink_connection(str(path))
    got = []
    while (m := log.recv_match()) is not None:
        got.append((m.get_type(), round(m._timestamp * 1e6)))
    assert [g[0] for g in got] == ["HEARTBEAT"] + ["ODOMETRY"] * 5
    assert got[3][1] == t0 + 3000
    assert [t for t, _ in iter_tlog(path)][:2] == [t0, t0 + 1000]


def _recorded(path):
    """A tlog of ``_frames()``, stamped now."""
    w = TlogWriter(path)
    for f in _frames():
        w.write(f)
    w.close()
    return path


def test_replay_transport_drives_a_session(tmp_path):
    path = _recorded(tmp_path / "b.tlog")
    t = open_transport(f"tlog:{path}")
    s = Session(t)
    s.connect(timeout_s=1.0)
    assert s.vehicle.system_id == 1 and s.vehicle.main_mode == 6
    xs = []
    while (ev := s.wait_state(0.05)) is not None:
        xs.append(ev.state.p_i[0])
    # latest_only drains what is queued, so replay hands over the newest state; all frames were consumed
    assert xs[-1] == 4.0 and t.exhausted
    assert s.stats.states == 5
    assert any(b[0] == 0xFD for b in t.written)  # our own HEARTBEAT went to the transport's `written`
    s.close()


def test_replay_every_state_with_latest_only_off(tmp_path):
    path = _recorded(tmp_path / "c.tlog")
    s = Session.open(parse_url(str(path)), latest_only=False)
    s.connect(timeout_s=1.0)
    first = s.poll_state()  # non-blocking, but it does read what is queued
    assert first is not None and first.state.p_i[0] == 0.0
    xs = [(first.state.p_i[0], first.time_us)]
    while (ev := s.wait_state(0.05)) is not None:
        xs.append((ev.state.p_i[0], ev.time_us))
    assert xs == [(float(i), 1000 * (i + 1)) for i in range(5)]
    s.close()


def test_unwritable_tlog_is_a_typed_error(tmp_path):
    import pytest
    with pytest.raises(TransportError, match="cannot open tlog"):
        Session.open("udp://127.0.0.1:0", tlog=str(tmp_path / "no-such-dir" / "x.tlog"))
