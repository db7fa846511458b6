"""The airframe's outputs split into PX4's ``ActuatorMotors`` and ``ActuatorServos`` (direct_actuator).

PX4 v1.15+ drives outputs by *function*: ``Motor1..Motor12`` take ``ActuatorMotors.control[0..11]``,
``Servo1..Servo8`` (``..Servo15`` from release/1.18) take ``ActuatorServos.control[..]``
(src/lib/mixer_module/functions/FunctionMotors.hpp, FunctionServos.hpp). The airframe file names each
output's function (``px4_function``), so control *i* of ``send_actuators`` (the airframe's output order)
goes to the slot its function names. Up to 12 motors and 8 (15) servos: the tilt-wing's 8 motors and 2
surfaces fit, where MAVLink's one actuator-control group carries 8 controls in all.

Values (interface obligation 5): motors 0…1, servos −1…1. A non-finite value is replaced by the channel's
safe value (motor 0 = idle, servo 0 = neutral) and counted; out of range is clipped and counted. A motor is
never published below 0: PX4 maps a negative value of a non-reversible motor to NaN = stopped
(FunctionMotors::updateValues, "values[i] < -FLT_EPSILON → NAN", PX4-Autopilot main and v1.15/v1.16).
NaN goes only into the slots the airframe does not use (PX4: "output off", the disarmed value).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Sequence

from ...airframe import Airframe

N_MOTOR_SLOTS = 12  # ActuatorMotors.control (NUM_CONTROLS = 12, every set)
NAN = float("nan")
_FUNCTION_RE = re.compile(r"^(Motor|Servo)([1-9][0-9]?)$")


class OutputMapError(ValueError):
    """The airframe's outputs do not fit PX4's ActuatorMotors / ActuatorServos (names file and output)."""


@dataclass(frozen=True)
class OutputMap:
    """Where each of the airframe's outputs goes: ``slots[i] = ("motor" | "servo", slot index)``."""

    names: tuple[str, ...]
    slots: tuple[tuple[str, int], ...]
    n_servo_slots: int
    safe: tuple[float, ...]

    @classmethod
    def from_airframe(cls, airframe: Airframe, n_servo_slots: int,
                      safe: Sequence[float] | None = None) -> "OutputMap":
        slots, seen = [], set()
        for name in airframe.outputs:
            function = airframe.output_function(name)
            match = _FUNCTION_RE.match(function)
            where = f"{airframe.source_path}: output {name!r} (px4_function {function!r})"
            if match is None:
                raise OutputMapError(f"{where}: over DDS an output is a PX4 MotorN or ServoN function")
            kind, index = match[1].lower(), int(match[2]) - 1
            limit = N_MOTOR_SLOTS if kind == "motor" else n_servo_slots
            if index >= limit:
                raise OutputMapError(f"{where}: ActuatorMotors has {N_MOTOR_SLOTS} motors, this PX4's "
                                     f"ActuatorServos {n_servo_slots} servos")
            if (kind, index) in seen:
                raise OutputMapError(f"{where}: a second output on the same PX4 function")
            seen.add((kind, index))
            slots.append((kind, index))
        safe_values = tuple(float(v) for v in safe) if safe is not None else (0.0,) * len(slots)
        if len(safe_values) != len(slots) or not all(math.isfinite(v) for v in safe_values):
            raise ValueError(f"safe values: need {len(slots)} finite values")
        return cls(tuple(airframe.outputs), tuple(slots), n_servo_slots, safe_values)

    @property
    def n(self) -> int:
        return len(self.slots)

    @property
    def motor_outputs(self) -> tuple[int, ...]:
        """Indices (in output order) of the motors."""
        return tuple(i for i, (kind, _) in enumerate(self.slots) if kind == "motor")

    def checked(self, controls: Sequence[float], stats) -> list[float]:
        """Finite, in-range values in output order; ``stats.controls_nonfinite`` / ``controls_clipped``
        count the replacements."""
        if len(controls) > len(self.slots):
            raise ValueError(f"send_actuators takes the airframe's {len(self.slots)} outputs "
                             f"({', '.join(self.names)}), got {len(controls)} values")
        controls = list(controls) + list(self.safe[len(controls):])  # missing outputs: their safe value
        out = []
        for (kind, _), c, safe in zip(self.slots, controls, self.safe):
            c = float(c)
            lo = 0.0 if kind == "motor" else -1.0
            if not math.isfinite(c):
                stats.controls_nonfinite += 1
                c = safe
            elif c > 1.0 or c < lo:
                stats.controls_clipped += 1
                c = 1.0 if c > 1.0 else lo
            out.append(c)
        return out

    def split(self, values: Sequence[float]) -> tuple[list[float], list[float]]:
        """(ActuatorMotors.control, ActuatorServos.control): NaN in every slot not used."""
        motors, servos = [NAN] * N_MOTOR_SLOTS, [NAN] * self.n_servo_slots
        for (kind, index), v in zip(self.slots, values):
            (motors if kind == "motor" else servos)[index] = v
        return motors, servos

    @property
    def uses_servos(self) -> bool:
        return any(kind == "servo" for kind, _ in self.slots)
