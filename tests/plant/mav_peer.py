"""Test peers for the plant's MAVLink tests: independent pymavlink clients on real loopback sockets.

- :class:`Px4SimClient` behaves towards the plant as PX4's ``simulator_mavlink`` does: it connects to
  the simulator's TCP server as a client, sends HEARTBEAT, asks for HIL_STATE_QUATERNION with
  SET_MESSAGE_INTERVAL, and answers HIL_SENSOR with HIL_ACTUATOR_CONTROLS (lockstep flag).
- :class:`MavClient` is an offboard computer / GCS on UDP (pymavlink ``mavutil``).
- :func:`run_in_thread` runs a plant loop in a background thread for the duration of a ``with``.
- :func:`software_pixhawk` builds the software Pixhawk on a JSBSim plant towards a fresh :class:`MavClient`
  and runs it for the duration of a ``with``.
"""

from __future__ import annotations

import math
import os
import select
import socket
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mavlink

ROOT = Path(__file__).resolve().parents[2]
M = mavlink


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Px4SimClient:
    """PX4's simulator_mavlink side of the HIL exchange, over TCP."""

    def __init__(self, port: int, timeout_s: float = 10.0):
        deadline = time.monotonic() + timeout_s
        while True:
            try:
                self.sock = socket.create_connection(("127.0.0.1", port), timeout=1.0)
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.02)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.mav = M.MAVLink(None, srcSystem=1, srcComponent=1)
        self.mav.robust_parsing = True
        self.pending: list = []

    def send(self, msg) -> None:
        self.sock.sendall(msg.pack(self.mav))

    def hello(self, state_interval_us: int = 5000) -> None:
        self.send(M.MAVLink_heartbeat_message(M.MAV_TYPE_QUADROTOR, M.MAV_AUTOPILOT_PX4, 0, 0, 0, 3))
        self.send(M.MAVLink_command_long_message(1, 1, M.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                 M.MAVLINK_MSG_ID_HIL_STATE_QUATERNION, state_interval_us,
                                                 0, 0, 0, 0, 0))

    def actuators(self, controls, armed: bool = True, lockstep: bool = True, t_us: int = 0) -> None:
        c = list(controls) + [0.0] * (16 - len(controls))
        self.send(M.MAVLink_hil_actuator_controls_message(
            t_us, c, M.MAV_MODE_FLAG_SAFETY_ARMED if armed else 0, 1 if lockstep else 0))

    def recv(self, timeout_s: float = 5.0):
        """Next message (any type) or None on timeout."""
        deadline = time.monotonic() + timeout_s
        while not self.pending:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return None
            r, _, _ = select.select([self.sock], [], [], remaining)
            if r:
                data = self.sock.recv(65536)
                if not data:
                    return None
                self.pending.extend(m for m in (self.mav.parse_buffer(data) or [])
                                    if not isinstance(m, (M.MAVLink_bad_data,)))
        return self.pending.pop(0)

    def recv_sensor(self, timeout_s: float = 5.0, collect: list | None = None):
        """Messages up to and including the next HIL_SENSOR (the others go to ``collect``)."""
        while True:
            m = self.recv(timeout_s)
            if m is None:
                return None
            if m.get_type() == "HIL_SENSOR":
                return m
            if collect is not None:
                collect.append(m)

    def close(self) -> None:
        self.sock.close()


class MavClient:
    """An offboard computer or GCS on UDP: binds a free port the plant sends to (``--mavlink udpout``)."""

    def __init__(self, port: int | None = None, system_id: int = 255, component_id: int = 190):
        self.port = port or free_udp_port()
        self.conn = mavutil.mavlink_connection(f"udpin:127.0.0.1:{self.port}", source_system=system_id,
                                               source_component=component_id, dialect="common")
        self.texts: list[str] = []

    @property
    def mav(self):
        return self.conn.mav

    def send(self, msg) -> None:
        self.conn.mav.send(msg)

    def recv(self, types=None, timeout_s: float = 5.0, cond=None):
        """Next message of ``types`` (str or list) satisfying ``cond``; None on timeout."""
        if isinstance(types, str):
            types = [types]
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            m = self.conn.recv_match(blocking=True, timeout=min(0.2, max(0.01, deadline - time.monotonic())))
            if m is None:
                continue
            if m.get_type() == "STATUSTEXT":
                self.texts.append(m.text)
            if types is not None and m.get_type() not in types:
                continue
            if cond is None or cond(m):
                return m
        return None

    def drain(self) -> int:
        """Read what has arrived (keeping the STATUSTEXTs), so that a busy stream cannot overflow the socket
        buffer while a test does something else; returns the number of messages read."""
        n = 0
        while (m := self.conn.recv_match(blocking=False)) is not None:
            n += 1
            if m.get_type() == "STATUSTEXT":
                self.texts.append(m.text)
        return n

    def saw_text(self, part: str, timeout_s: float = 5.0) -> bool:
        """A STATUSTEXT containing ``part`` arrived (already, or within ``timeout_s``)."""
        if any(part in t for t in self.texts):
            return True
        return self.recv("STATUSTEXT", timeout_s, cond=lambda m: part in m.text) is not None

    def wait_heartbeat(self, timeout_s: float = 10.0):
        return self.recv("HEARTBEAT", timeout_s)

    def command(self, cmd: int, *params: float, target=(1, 1), use_int: bool = False, timeout_s: float = 5.0):
        p = list(params) + [0.0] * (7 - len(params))
        if use_int:
            self.send(M.MAVLink_command_int_message(target[0], target[1], 0, cmd, 0, 0, p[0], p[1], p[2], p[3],
                                                    int(p[4]), int(p[5]), p[6]))
        else:
            self.send(M.MAVLink_command_long_message(target[0], target[1], cmd, 0, *p))
        return self.recv("COMMAND_ACK", timeout_s, cond=lambda m: m.command == cmd)

    def actuators(self, controls, t_us: int = 0, target=(1, 1), group: int = 0) -> None:
        c = list(controls) + [0.0] * (8 - len(controls))
        self.send(M.MAVLink_set_actuator_control_target_message(t_us, group, target[0], target[1], c))

    def close(self) -> None:
        self.conn.close()


@contextmanager
def run_in_thread(loop, **run_kwargs):
    """Run ``loop.run(stop)`` in a daemon thread; stop and join it on exit."""
    stop = threading.Event()
    error: list = []

    def target():
        try:
            loop.run(stop.is_set, **run_kwargs)
        except BaseException as e:  # surfaced in the test thread below
            error.append(e)

    th = threading.Thread(target=target, daemon=True)
    th.start()
    try:
        yield th
    finally:
        stop.set()
        th.join(timeout=20)
    if error:
        raise error[0]
    assert not th.is_alive(), "plant loop did not stop"


@contextmanager
def software_pixhawk(*, airframe: str = "quadrotor", seed: int = 7, initial: str = "ground", log=None,
                     **build_kwargs):
    """``(client, loop)``: the software Pixhawk (plant.pixhawk.runner) on a real JSBSim plant, its offboard link
    sending to a new :class:`MavClient` over loopback UDP, running in a thread; ``build_kwargs`` go to
    ``build_software_pixhawk`` (lockstep, params, pipeline, …)."""
    from plant.physics.model import Plant, PlantConfig
    from plant.pixhawk.runner import build_software_pixhawk

    client = MavClient()
    cfg = PlantConfig(airframe=airframe, seed=seed, initial=initial)
    loop = build_software_pixhawk(Plant(cfg), cfg, mavlink_url=f"udpout:127.0.0.1:{client.port}", gcs_url=None,
                                  log=log or (lambda s: None), **build_kwargs)
    try:
        with run_in_thread(loop):
            assert client.wait_heartbeat() is not None
            yield client, loop
    finally:
        client.close()
        for link in loop.links:
            link.close()


def start_plant(*args: str, timeout_s: float = 60.0):
    """Start ``python -m plant ARGS`` and wait for its READY line; returns (process, fields)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    proc = subprocess.Popen([sys.executable, "-m", "plant", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        r, _, _ = select.select([proc.stdout], [], [], 0.5)
        if r:
            line = proc.stdout.readline()
            if not line:
                break
            if line.startswith("READY "):
                fields = dict(kv.split("=", 1) for kv in line.split()[1:])
                return proc, fields
        if proc.poll() is not None:
            break
    proc.kill()
    out, err = proc.communicate(timeout=10)
    raise AssertionError(f"plant did not become ready: rc={proc.returncode}\n{out}\n{err}")


def stop_plant(proc, sig=2, timeout_s: float = 20.0) -> tuple[int, str, str]:
    proc.send_signal(sig)
    try:
        out, err = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate(timeout=10)
    return proc.returncode, out, err


def isa_pressure_hpa(alt_m: float) -> float:
    return 1013.25 * (1.0 - 0.0065 * alt_m / 288.15) ** 5.255877


def norm(v) -> float:
    return math.sqrt(sum(x * x for x in v))
