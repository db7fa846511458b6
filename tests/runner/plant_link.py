"""A vehicle link that is the JSBSim plant itself, in process (no sockets, no software Pixhawk): each
``wait_state`` steps the plant one control period with the last actuator signals and answers with its true
state; the vehicle status is the link's own ``VehicleStatus``, armed in OFFBOARD until a test changes it. It has
the link interface the flight loop uses (``wait_state``, ``send_actuators``, ``vehicle``), so
``fly_mission`` runs against it unchanged; a test may fault it (a gap, a NaN, a repeated sample) at a time."""

from __future__ import annotations

import time
from dataclasses import dataclass

from pymavlink.dialects.v20 import common as mavlink

from plant.physics.model import Plant, PlantConfig
from unicontrol_offboard import frames as fr
from unicontrol_offboard.control import State
from unicontrol_offboard.link.px4 import MAIN_OFFBOARD, VehicleStatus, pack_custom_mode


@dataclass(frozen=True, slots=True)
class Event:
    """What ``Session.wait_state`` returns: the state and when it arrived (perf_counter_ns)."""

    state: State
    arrival_ns: int


class PlantLink:
    def __init__(self, airframe: str, initial: str, period_s: float = 0.005, steps_per_period: int = 5):
        self.plant = Plant(PlantConfig(airframe=airframe, initial=initial, sensor_noise=False))
        self.period_s, self.steps_per_period = period_s, steps_per_period
        self.vehicle = VehicleStatus(system_id=1, component_id=1, custom_mode=pack_custom_mode(MAIN_OFFBOARD),
                                     base_mode=mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
        self.sent: list[tuple[float, ...]] = []  # every actuator message, in order
        self.states = 0  # states answered
        self.fault = None  # a function (state, link) -> the state to answer with, or None for a gap

    def wait_state(self, timeout_s: float) -> Event | None:
        if self.sent:  # the vehicle flies the last command for one control period
            self.plant.set_actuators(self.sent[-1], True)
            for _ in range(self.steps_per_period):
                self.plant.step()
        tr = self.plant.truth
        state = State(tr.pos_ned_m, fr.to_body(tr.q_nb, tr.vel_ned_m_s), tr.q_nb, tr.omega_b_rad_s, tr.time_us * 1e-6)
        if self.fault is not None:
            state = self.fault(state, self)
            if state is None:
                return None
        self.states += 1
        return Event(state, time.perf_counter_ns())

    def send_actuators(self, signals) -> int:
        self.sent.append(tuple(signals))
        return time.perf_counter_ns()

    def close(self) -> None:
        self.plant.close()
