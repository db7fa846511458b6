"""What an allocation step depends on (operating point) and what it returns (result)."""

from __future__ import annotations

from dataclasses import dataclass

from ..frames import Vec3


@dataclass(frozen=True)
class OperatingPoint:
    """What the effectiveness depends on besides geometry."""

    j: tuple[float, ...]  # advance ratio per rotor (airframe.rotors order), Eq. (59)
    v_s: tuple[float, ...]  # filtered, floored slipstream per surface (airframe.surfaces order), m/s
    gamma_rad: float | None = None  # wing tilt γ (tilt-wing only)

    @classmethod
    def _make(cls, j, v_s, gamma_rad) -> "OperatingPoint":
        """Fast constructor for the control loop (fills the instance dict directly; same result)."""
        obj = object.__new__(cls)
        obj.__dict__.update(j=j, v_s=v_s, gamma_rad=gamma_rad)
        return obj


@dataclass(frozen=True)
class AllocationResult:
    names: tuple[str, ...]  # airframe.outputs
    signals: tuple[float, ...]  # RPM / deg / Hz, outputs order
    units: tuple[str, ...]
    normalized: tuple[float, ...]  # PX4 style, see module docstring
    commanded_force: float
    commanded_moment: Vec3
    achieved_force: float  # B(op) x of the limited signals, same effectiveness
    achieved_moment: Vec3
    saturated: bool
    saturated_flags: tuple[bool, ...]  # output held at one of its limits
    variables: tuple[float, ...]  # x: u² (RPM²) / deg / flapper thrust (N)
    feasible: bool | None = None  # tilt-wing QP: commanded wrench achievable within limits

    @classmethod
    def _make(cls, names, signals, units, normalized, commanded_force, commanded_moment, achieved_force,
              achieved_moment, saturated, saturated_flags, variables, feasible) -> "AllocationResult":
        """Fast constructor for the control loop (fills the instance dict directly; same result)."""
        obj = object.__new__(cls)
        obj.__dict__.update(
            names=names, signals=signals, units=units, normalized=normalized, commanded_force=commanded_force,
            commanded_moment=commanded_moment, achieved_force=achieved_force, achieved_moment=achieved_moment,
            saturated=saturated, saturated_flags=saturated_flags, variables=variables, feasible=feasible)
        return obj
