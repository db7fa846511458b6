"""A scripted PX4-side DDS peer for the link tests (a real Cyclone participant in its own process), built on
px4dds.endpoints.px4_side. It stands in for the software Pixhawk's DDS face until that lands; it behaves as
commander does where the tests look (PX4 v1.16 commander/offboardCheck.cpp, DDS-CONTRACT 5-7):

* VehicleStatus on change and at 2 Hz; VehicleLandDetected (landed while disarmed or never lifted: it has
  no physics) unless --no-land-detected; VehicleControlMode (allocation off in OFFBOARD + direct_actuator).
* VehicleOdometry: --lockstep → one per ActuatorMotors (5 ms of vehicle time each), and at 20 Hz of wall
  time after 0.5 s without one; else every 10 ms (100 Hz, PX4's bridge rate).
* VehicleCommand → one VehicleCommandAck: ARM_DISARM, DO_SET_MODE (OFFBOARD only while an
  OffboardControlMode with a flag is fresher than --loss-s, else DENIED; --deny-loiter refuses Hold),
  anything else UNSUPPORTED; --silent: no acks at all.
* Offboard loss: in OFFBOARD with the OffboardControlMode older than --loss-s → POSCTL (COM_OBL_RC_ACT 0);
  a fresh one hands it back to OFFBOARD (the failsafe clears).
* Counts what it receives; ActuatorMotors with NaN or < 0 in a used slot count as ``bad_motors``. SIGTERM →
  prints ``STATS {json}`` and exits. Run: python -m tests.link.dds.px4_peer DOMAIN SET [options].
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import time

from px4dds.config import open_participant
from px4dds.endpoints import px4_side
from px4dds.types.constants import ArmingState, NavState
from px4dds.types.sets import MESSAGE_SETS

MODES = {(6, 0): NavState.OFFBOARD, (4, 3): NavState.AUTO_LOITER, (4, 6): NavState.AUTO_LAND, (3, 0): NavState.POSCTL}


class Peer:
    def __init__(self, args):
        self.args = args
        self.ms = MESSAGE_SETS[args.set]
        self.side = px4_side(open_participant(args.domain), self.ms, args.namespace, reader_depth=64)
        self.t0 = time.monotonic()
        self.nav, self.arming = NavState.POSCTL, ArmingState.DISARMED
        self.ocm_s, self.ocm_direct = -1e9, False
        self.vehicle_us = 1_000_000
        self.last_motor_s = -1e9
        self.stats = {"motors": 0, "bad_motors": 0, "servos": 0, "ocm": 0, "thrust": 0, "torque": 0,
                      "commands": 0, "motors_outside_offboard": 0, "odometry": 0, "last_motor": None,
                      "last_thrust": None, "last_torque": None, "last_ocm": None, "commands_seen": []}
        self.next_status_s = 0.0
        self.next_odo_s = 0.0
        self.used = args.used

    def now_us(self) -> int:
        return self.vehicle_us if self.args.lockstep else int((time.monotonic() - self.t0) * 1e6) + 1_000_000

    def write(self, key, **fields):
        if key in self.side.writers:
            self.side.writers[key].write(self.ms.idl(key)(**fields))

    def publish_status(self):
        self.write("vehicle_status", timestamp=self.now_us(), nav_state=int(self.nav), arming_state=int(self.arming))
        if not self.args.no_land_detected:
            self.write("vehicle_land_detected", timestamp=self.now_us(), landed=True)
        direct = self.nav == NavState.OFFBOARD and self.ocm_direct
        self.write("vehicle_control_mode", timestamp=self.now_us(), flag_armed=self.arming == ArmingState.ARMED,
                   flag_control_offboard_enabled=self.nav == NavState.OFFBOARD, flag_control_allocation_enabled=not direct)

    def publish_odometry(self):
        t = self.now_us()
        nan = float("nan")
        pos = [nan, nan, nan] if self.args.nan_after and self.stats["odometry"] >= self.args.nan_after else [0.0, 0.0, -0.05]
        self.write("vehicle_odometry", timestamp=t, timestamp_sample=t, pose_frame=1, position=pos,
                   q=[1.0, 0.0, 0.0, 0.0], velocity_frame=1, velocity=[0.0, 0.0, 0.0], angular_velocity=[0.0, 0.0, 0.0])
        self.stats["odometry"] += 1

    def on_command(self, cmd):
        self.stats["commands"] += 1
        self.stats["commands_seen"].append([int(cmd.command), cmd.param1, cmd.param2, cmd.param3,
                                            int(cmd.source_system), int(cmd.source_component), bool(cmd.from_external)])
        if self.args.silent:
            return
        result = 3
        if cmd.command == 400:
            result = 0
            self.arming = ArmingState.ARMED if cmd.param1 > 0.5 else ArmingState.DISARMED
        elif cmd.command == 176:
            want = MODES.get((int(cmd.param2), int(cmd.param3)))
            fresh = time.monotonic() - self.ocm_s < self.args.loss_s
            if want is None or (want == NavState.OFFBOARD and not fresh) or \
                    (want == NavState.AUTO_LOITER and self.args.deny_loiter):
                result = 2
            else:
                result, self.nav = 0, want
        self.write("vehicle_command_ack", timestamp=self.now_us(), command=cmd.command, result=result,
                   target_system=cmd.source_system, target_component=cmd.source_component, from_external=True)
        self.publish_status()

    def on_motors(self, m):
        st = self.stats
        st["motors"] += 1
        st["last_motor"] = [None if math.isnan(c) else c for c in m.control] + [m.timestamp, m.timestamp_sample]
        if any(math.isnan(m.control[i]) or m.control[i] < 0.0 for i in range(self.used)):
            st["bad_motors"] += 1
        if self.nav != NavState.OFFBOARD:
            st["motors_outside_offboard"] += 1
        self.last_motor_s = time.monotonic()
        if self.args.lockstep:
            self.vehicle_us += 5000
            self.publish_odometry()

    def turn(self):
        for key, reader in self.side.readers.items():
            for s in reader.take(N=64):
                if not s.sample_info.valid_data:
                    continue
                if key == "offboard_control_mode":
                    self.stats["ocm"] += 1
                    self.stats["last_ocm"] = [s.timestamp, s.thrust_and_torque, s.direct_actuator, s.position]
                    if any((s.position, s.velocity, s.acceleration, s.attitude, s.body_rate,
                            getattr(s, "thrust_and_torque", False), getattr(s, "direct_actuator", False))):
                        self.ocm_s, self.ocm_direct = time.monotonic(), bool(getattr(s, "direct_actuator", False))
                elif key == "vehicle_command":
                    self.on_command(s)
                elif key == "actuator_motors":
                    self.on_motors(s)
                elif key == "actuator_servos":
                    self.stats["servos"] += 1
                    self.stats["last_servos"] = [None if math.isnan(c) else c for c in s.control]
                elif key in ("vehicle_thrust_setpoint", "vehicle_torque_setpoint"):
                    name = key.split("_")[1]
                    self.stats[name] += 1
                    self.stats[f"last_{name}"] = list(s.xyz)
        now = time.monotonic()
        if self.nav == NavState.OFFBOARD and now - self.ocm_s > self.args.loss_s:
            self.nav = NavState.POSCTL  # COM_OBL_RC_ACT 0: Position mode
            self.publish_status()
        if now >= self.next_status_s:
            self.publish_status()
            self.next_status_s = now + 0.5
        period = 0.05 if self.args.lockstep else 0.01
        if now >= self.next_odo_s and (not self.args.lockstep or now - self.last_motor_s > 0.5):
            if self.args.lockstep:
                self.vehicle_us += 5000
            self.publish_odometry()
            self.next_odo_s = now + period


def main(argv=None) -> int:
    p = argparse.ArgumentParser()
    p.add_argument("domain", type=int)
    p.add_argument("set")
    p.add_argument("--namespace")
    p.add_argument("--lockstep", action="store_true")
    p.add_argument("--silent", action="store_true")
    p.add_argument("--deny-loiter", action="store_true")
    p.add_argument("--no-land-detected", action="store_true")
    p.add_argument("--loss-s", type=float, default=1.0)
    p.add_argument("--used", type=int, default=4)
    p.add_argument("--nan-after", type=int, default=0)
    p.add_argument("--seconds", type=float, default=60.0)
    peer = Peer(p.parse_args(argv))
    done = []
    signal.signal(signal.SIGTERM, lambda *a: done.append(1))
    print("READY", flush=True)
    end = time.monotonic() + peer.args.seconds
    while not done and time.monotonic() < end:
        peer.turn()
        time.sleep(0.001)
    print("STATS " + json.dumps(peer.stats), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
