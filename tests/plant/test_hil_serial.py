"""HITL over a serial line: the HIL bridge on the slave side of a pseudo-terminal pair, a PX4-like peer on
the master side. Real time only; HIL_ACTUATOR_CONTROLS ``flags`` is PX4's motor bitmask, not lockstep."""

from __future__ import annotations

import os
import select
import threading
import time

from pymavlink.dialects.v20 import common as mavlink

from mavio import Endpoint
from mavio.serial_tty import SerialTransport
from plant.hil.bridge import HilBridge, run_hil
from plant.physics.model import Plant, PlantConfig

M = mavlink


def test_hitl_over_a_pty_pair_runs_in_real_time_and_applies_actuators():
    master, slave = os.openpty()
    plant = Plant(PlantConfig(airframe="quadrotor", seed=1))
    link = Endpoint.open(f"serial:{os.ttyname(slave)}:921600", 1, 51)
    transport = link.transport
    assert isinstance(transport, SerialTransport)
    bridge = HilBridge(plant, link, steps_per_exchange=4, allow_lockstep=False, log=lambda s: None)
    stop = threading.Event()
    th = threading.Thread(target=run_hil, args=(bridge, stop.is_set, 0.004), daemon=True)
    th.start()
    mav = M.MAVLink(None, srcSystem=1, srcComponent=1)
    mav.robust_parsing = True
    sensors, t_end = [], time.monotonic() + 20.0
    try:
        while len(sensors) < 60 and time.monotonic() < t_end:
            r, _, _ = select.select([master], [], [], 0.5)
            if not r:
                continue
            for m in mav.parse_buffer(os.read(master, 65536)) or []:
                if m.get_type() == "HIL_SENSOR":
                    sensors.append(m)
                    # PX4 in HITL: flags = motor-channel bitmask (0x0F), armed
                    c = [1.0, 1.0, 1.0, 1.0] + [0.0] * 12
                    os.write(master, M.MAVLink_hil_actuator_controls_message(
                        m.time_usec, c, M.MAV_MODE_FLAG_SAFETY_ARMED, 0x0F).pack(mav))
    finally:
        stop.set()
        th.join(timeout=20)
        transport.close()
        os.close(master)
        os.close(slave)
    assert len(sensors) >= 60
    t = [s.time_usec for s in sensors]
    assert all(b - a == 4000 for a, b in zip(t, t[1:]))
    assert bridge.stats.actuator_msgs > 10
    assert bridge.armed and not bridge.lockstep  # the motor bitmask is not a lockstep request
    assert bridge.outputs == [1.0, 1.0, 1.0, 1.0]
    assert bridge.stats.lockstep_timeouts == 0
