"""A PX4-like MAVLink peer for protocol tests: a real MAVLink endpoint over real sockets or a pty.

It is a test *peer*, not a mock of our code: it uses only pymavlink and its own byte I/O (it never imports
``unicontrol_offboard``), sends HEARTBEATs with PX4's custom-mode packing, answers COMMAND_LONG with
COMMAND_ACK (behaviour configurable per command: accept, deny, unsupported, silent, in_progress, drop_first),
streams ODOMETRY / ATTITUDE_QUATERNION / LOCAL_POSITION_NED / EXTENDED_SYS_STATE at the intervals
SET_MESSAGE_INTERVAL asked for, and records what it received.
"""

from __future__ import annotations

import os
import select
import socket
import math
import threading
import time

from pymavlink.dialects.v20 import common as mavlink

NAN21 = [float("nan")] + [0.0] * 20


class UdpIO:
    """UDP endpoint bound to loopback; sends to ``peer`` (or to whoever wrote last if ``peer`` is None)."""

    def __init__(self, peer=None):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.peer = peer

    @property
    def address(self):
        return self.sock.getsockname()

    def recv(self, timeout_s):
        r, _, _ = select.select([self.sock], [], [], timeout_s)
        if not r:
            return b""
        data, addr = self.sock.recvfrom(65535)
        if self.peer is None:
            self.peer = addr
        return data

    def send(self, data):
        if self.peer is not None:
            self.sock.sendto(data, self.peer)

    def close(self):
        self.sock.close()


class TcpServerIO:
    """A TCP server on loopback accepting one client (as PX4 SITL's TCP MAVLink port does)."""

    def __init__(self):
        self.server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.server.bind(("127.0.0.1", 0))
        self.server.listen(1)
        self.conn = None
        self._lock = threading.Lock()

    @property
    def address(self):
        return self.server.getsockname()

    def recv(self, timeout_s):
        if self.conn is None:
            r, _, _ = select.select([self.server], [], [], timeout_s)
            if r:
                conn, _ = self.server.accept()
                conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                self.conn = conn
            return b""
        r, _, _ = select.select([self.conn], [], [], timeout_s)
        return self.conn.recv(65535) if r else b""

    def send(self, data):
        if self.conn is not None:
            with self._lock:
                self.conn.sendall(data)

    def close(self):
        if self.conn is not None:
            self.conn.close()
        self.server.close()


class PtyIO:
    """The master side of a pty pair; the session opens the slave as a serial device."""

    def __init__(self, master_fd):
        self.fd = master_fd

    def recv(self, timeout_s):
        r, _, _ = select.select([self.fd], [], [], timeout_s)
        if not r:
            return b""
        try:
            return os.read(self.fd, 4096)
        except OSError:
            return b""

    def send(self, data):
        os.write(self.fd, data)

    def close(self):
        pass


class FakeVehicle:
    """PX4-like vehicle. ``state`` = dict(p, v_ned, v_body, q, omega) sent verbatim (the test supplies a
    hand-computed ``v_body`` so that nothing here depends on the code under test)."""

    def __init__(self, io, *, system_id=1, component_id=1, heartbeat_hz=20.0, child_frame_id=12,
                 default_rates=None, behaviour=None, apply_modes=True, landed_state=1, state=None,
                 refuse_streams=(), deny_texts=None, max_rates=None, deny_modes=()):
        self.io = io
        self.mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self.mav.robust_parsing = True
        self.heartbeat_period = 1.0 / heartbeat_hz
        self.child_frame_id = child_frame_id
        self.behaviour = dict(behaviour or {})
        self.apply_modes = apply_modes
        self.refuse_streams = set(refuse_streams)  # message ids whose SET_MESSAGE_INTERVAL is UNSUPPORTED
        self.deny_texts = dict(deny_texts or {})  # command -> STATUSTEXT sent just after its DENIED ack, as PX4
        self.deny_modes = set(deny_modes)  # (main, sub) modes DO_SET_MODE is DENIED for (PX4: Hold without GPS)
        self.max_rates = dict(max_rates or {})  # message id -> the most it streams (PX4's EKF2: odometry <= 100 Hz)
        self.landed_state = landed_state
        self.state = state or dict(p=(1.0, 2.0, -3.0), v_ned=(0.0, 0.0, 0.0), v_body=(0.0, 0.0, 0.0),
                                   q=(1.0, 0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0))
        self.default_intervals = {k: 1.0 / v for k, v in (default_rates or {}).items()}
        self.intervals = dict(self.default_intervals)
        self.armed = False
        self.custom_mode = 3 << 16  # POSCTL
        self.received = []
        self.commands = []  # (command, confirmation)
        self.lock = threading.Lock()
        self._t0 = time.monotonic()
        self._next = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True, name="fake-vehicle")
        self._delayed = []  # (due, message)

    # ---------------------------------------------------------------- control
    def start(self):
        self._thread.start()
        return self

    def stop(self):
        self._stop.set()
        self._thread.join(timeout=5)
        self.io.close()

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()

    def send(self, msg):
        with self.lock:
            buf = msg.pack(self.mav)
        self.io.send(buf)

    def send_raw(self, data: bytes):
        self.io.send(data)

    def frame(self, msg) -> bytes:
        with self.lock:
            return bytes(msg.pack(self.mav))

    def received_of(self, msg_type):
        with self.lock:
            return [m for m in self.received if m.get_type() == msg_type]

    # ---------------------------------------------------------------- messages
    def now_us(self):
        return int((time.monotonic() - self._t0) * 1e6)

    def heartbeat(self):
        base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (mavlink.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0)
        return mavlink.MAVLink_heartbeat_message(mavlink.MAV_TYPE_QUADROTOR, mavlink.MAV_AUTOPILOT_PX4, base,
                                                 self.custom_mode, mavlink.MAV_STATE_STANDBY, 3)

    def odometry(self):
        s = self.state
        v = s["v_body"] if self.child_frame_id in (12, 8, 9) else s["v_ned"]
        return mavlink.MAVLink_odometry_message(
            self.now_us(), mavlink.MAV_FRAME_LOCAL_NED, self.child_frame_id, *s["p"], list(s["q"]), *v, *s["omega"],
            NAN21, NAN21, 0, mavlink.MAV_ESTIMATOR_TYPE_AUTOPILOT, 100)

    def attitude_quaternion(self):
        s = self.state
        return mavlink.MAVLink_attitude_quaternion_message(self.now_us() // 1000, *s["q"], *s["omega"], [0, 0, 0, 0])

    def local_position_ned(self):
        s = self.state
        return mavlink.MAVLink_local_position_ned_message(self.now_us() // 1000, *s["p"], *s["v_ned"])

    def extended_sys_state(self):
        return mavlink.MAVLink_extended_sys_state_message(0, self.landed_state)

    def _stream(self, mid):
        if mid == mavlink.MAVLINK_MSG_ID_ODOMETRY:
            return self.odometry()
        if mid == mavlink.MAVLINK_MSG_ID_ATTITUDE_QUATERNION:
            return self.attitude_quaternion()
        if mid == mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED:
            return self.local_position_ned()
        if mid == mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE:
            return self.extended_sys_state()
        if mid == mavlink.MAVLINK_MSG_ID_HIGHRES_IMU:  # note: it has a field named "id"
            return mavlink.MAVLink_highres_imu_message(self.now_us(), 0, 0, -9.8, *self.state["omega"], 0.2, 0, 0.4,
                                                       1013.0, 0, 0, 20.0, 0x1FFF, 0)
        return None

    # ---------------------------------------------------------------- commands
    def statustext(self, text: str, severity: int, chunk_id: int = 7):
        """STATUSTEXT as PX4 sends it: in 50-character chunks sharing a non-zero id when it is longer."""
        data = text.encode()
        if len(data) <= 50:
            return self.send(mavlink.MAVLink_statustext_message(severity, data, 0, 0))
        for seq, i in enumerate(range(0, len(data) + 1, 50)):  # the last chunk is shorter (maybe empty)
            self.send(mavlink.MAVLink_statustext_message(severity, data[i:i + 50], chunk_id, seq))

    def _ack(self, msg, result):
        self.send(mavlink.MAVLink_command_ack_message(msg.command, result, 0, 0, msg.get_srcSystem(),
                                                      msg.get_srcComponent()))

    def _handle_command(self, msg):
        with self.lock:
            self.commands.append((msg.command, msg.confirmation))
        how = self.behaviour.get(msg.command, "accept")
        if how == "silent":
            return
        if msg.command == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL and int(msg.param1) in self.refuse_streams:
            return self._ack(msg, mavlink.MAV_RESULT_UNSUPPORTED)
        if how == "drop_first" and msg.confirmation == 0:
            return
        if msg.command == mavlink.MAV_CMD_DO_SET_MODE and (int(msg.param2), int(msg.param3)) in self.deny_modes:
            how = "deny"
        if how == "deny":
            self._ack(msg, mavlink.MAV_RESULT_DENIED)
            if msg.command in self.deny_texts:
                self.statustext(self.deny_texts[msg.command], mavlink.MAV_SEVERITY_CRITICAL)
            return
        if how == "unsupported":
            return self._ack(msg, mavlink.MAV_RESULT_UNSUPPORTED)
        if how == "in_progress":
            self._ack(msg, mavlink.MAV_RESULT_IN_PROGRESS)
            self._delayed.append((time.monotonic() + 0.2, msg))
            return
        self._execute(msg)
        self._ack(msg, mavlink.MAV_RESULT_ACCEPTED)

    def _execute(self, msg):
        c = msg.command
        if c == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            mid, interval_us = int(msg.param1), msg.param2
            if interval_us < 0:
                self.intervals.pop(mid, None)
            elif interval_us == 0:  # back to the default rate
                if mid in self.default_intervals:
                    self.intervals[mid] = self.default_intervals[mid]
                else:
                    self.intervals.pop(mid, None)
            else:
                self.intervals[mid] = max(interval_us * 1e-6, 1.0 / self.max_rates.get(mid, math.inf))
        elif c == mavlink.MAV_CMD_COMPONENT_ARM_DISARM:
            self.armed = msg.param1 == 1.0
        elif c == mavlink.MAV_CMD_DO_SET_MODE and self.apply_modes:
            self.custom_mode = (int(msg.param2) << 16) | (int(msg.param3) << 24)

    # ---------------------------------------------------------------- loop
    def _run(self):
        next_hb = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            if now >= next_hb:
                self.send(self.heartbeat())
                next_hb = now + self.heartbeat_period
            for mid, interval in list(self.intervals.items()):
                due = self._next.get(mid, now)
                if now >= due:
                    msg = self._stream(mid)
                    if msg is not None:
                        self.send(msg)
                    self._next[mid] = max(due + interval, now)
            for item in list(self._delayed):
                if now >= item[0]:
                    self._delayed.remove(item)
                    self._execute(item[1])
                    self._ack(item[1], mavlink.MAV_RESULT_ACCEPTED)
            wake = min([next_hb] + list(self._next.values()))
            data = self.io.recv(max(0.0, min(0.005, wake - time.monotonic())))
            if not data:
                continue
            msgs = self.mav.parse_buffer(data) or []
            for m in msgs:
                if m.get_type() == "BAD_DATA":
                    continue
                with self.lock:
                    self.received.append(m)
                if m.get_type() == "COMMAND_LONG" and m.target_system == self.mav.srcSystem:
                    self._handle_command(m)
