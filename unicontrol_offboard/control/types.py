"""What the controller consumes and produces (Sect. 3, Fig. 2). Frames per ``unicontrol_offboard.frames``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from ..frames import IDENTITY_Q, Quat, Vec3

ZERO3: Vec3 = (0.0, 0.0, 0.0)


class NonFiniteInputError(ValueError):
    """State or reference contains NaN or ±inf; the controller refuses to compute an output."""


@dataclass(frozen=True, slots=True)
class State:
    """Pose and twist estimate (Sect. 2): p_i (NED, m), v_b (FRD, m/s), q (body→NED), ω_b (FRD, rad/s).

    ``time_s`` is the estimate's own timestamp (the MAVLink message time), used by the runner for dt.
    """

    p_i: Vec3 = ZERO3
    v_b: Vec3 = ZERO3
    q: Quat = IDENTITY_Q
    omega_b: Vec3 = ZERO3
    time_s: float = 0.0


@dataclass(frozen=True, slots=True)
class Reference:
    """Reference pose and twist from a trajectory generator (Sect. 3): p_i^ref (NED), q^ref,
    v_r^ref and ω_r^ref resolved in the reference body frame F_r.

    ``position_control=False`` switches the position controller off (Θ = 0, Sect. 3.1).
    """

    p_i: Vec3 = ZERO3
    q: Quat = IDENTITY_Q
    v_r: Vec3 = ZERO3
    omega_r: Vec3 = ZERO3
    position_control: bool = True


class ControlOutput(NamedTuple):
    """f_c (N, along f̂_b, in [0, f_c,max]), m_c (N·m, FRD) and what a log needs.

    A NamedTuple rather than a frozen dataclass: it is built once per control step, and a frozen
    dataclass's ``__init__`` costs several times more."""

    f_c: float
    m_c: Vec3
    q_ref_aug: Quat  # q̄^ref, Eq. (8)
    e_b: Vec3  # Eq. (13), rad
    theta: Vec3  # Θ after the ±θ_max clamp, Eq. (6), rad
    a_des_b: Vec3 = ZERO3  # Eq. (9)
    f_c_unclamped: float = 0.0


def require_finite(name: str, values) -> None:
    """Raise :class:`NonFiniteInputError` naming the field if any value is NaN or inf."""
    for v in values:
        if not math.isfinite(v):
            raise NonFiniteInputError(f"{name} contains a non-finite value: {tuple(values)!r}")
