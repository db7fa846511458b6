"""Endpoint (transport + parser + encoder) over real loopback UDP, and the in-process message pipe."""

import time

from pymavlink.dialects.v20 import common as mavlink

from mavio import Endpoint, InProcessLink

M = mavlink


def _heartbeat(kind=M.MAV_TYPE_GCS):
    return M.MAVLink_heartbeat_message(kind, M.MAV_AUTOPILOT_INVALID, 0, 0, 0, 3)


def _wait(endpoint, n, tries=200):
    """Poll (it never waits) until ``n`` messages came."""
    got = []
    for _ in range(tries):
        got += endpoint.poll()
        if len(got) >= n:
            break
        time.sleep(0.005)
    return got


def _next(endpoint, tries=200):
    for _ in range(tries):
        msg = endpoint.next_message()
        if msg is not None:
            return msg
        time.sleep(0.005)
    return None


def test_endpoints_talk_count_and_hand_messages_out_one_at_a_time():
    server = Endpoint.open("udpin:127.0.0.1:0", 1, 1)
    client = Endpoint.open(f"udpout:127.0.0.1:{server.transport.local_address[1]}", 255, 190)
    try:
        assert server.fileno() == server.transport.fileno()
        for i in range(3):
            client.send(M.MAVLink_command_long_message(1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, i, 0, 0, 0, 0, 0, 0))
        client.send_bytes(b"\xfd\x09garbage")  # from the partner: reaches the parser, which counts it
        got = _wait(server, 3)
        assert [int(m.param1) for m in got] == [0, 1, 2]
        assert [m.get_seq() for m in got] == [0, 1, 2]  # every frame carries the next sequence number
        assert got[0].get_srcSystem() == 255 and got[0].get_srcComponent() == 190
        assert client.stats.frames_out == 3 and server.stats.frames_in == 3
        assert server.stats.bad_frames >= 1
        server.send(_heartbeat(M.MAV_TYPE_QUADROTOR))
        server.send(_heartbeat(M.MAV_TYPE_FIXED_WING))
        first, second = _next(client), _next(client)
        assert (first.type, second.type) == (M.MAV_TYPE_QUADROTOR, M.MAV_TYPE_FIXED_WING)
        assert client.next_message() is None and client.poll() == []
    finally:
        client.close()
        server.close()


def test_in_process_pipe_delivers_at_once_to_a_handler_or_to_the_inbox():
    a, b = InProcessLink.pair()
    seen = []
    b.handler = seen.append
    a.send(_heartbeat())
    assert len(seen) == 1 and seen[0].type == M.MAV_TYPE_GCS  # synchronously, before send returned
    b.send(_heartbeat(M.MAV_TYPE_QUADROTOR))
    b.send(_heartbeat(M.MAV_TYPE_FIXED_WING))
    assert a.next_message().type == M.MAV_TYPE_QUADROTOR
    assert [m.type for m in a.poll()] == [M.MAV_TYPE_FIXED_WING] and a.poll() == []
    assert (a.stats.frames_out, a.stats.frames_in, b.stats.frames_in) == (1, 2, 1)
    assert a.fileno() is None
