"""Model-mismatch knobs of the plant (``PlantConfig.sets``, ``--set NAME=VALUE`` on the command line).

The controller believes the airframe files (airframes/*.toml); these knobs make the plant differ
from that belief the way a real aircraft differs from its model. Model knobs change the JSBSim
model (``params/*`` properties, or the mass balance, which JSBSim only reads from XML, so the
plant loads a patched copy); sensor knobs go to plant/sensors/models.py.

Model knobs (both airframes unless marked):
  thrust_scale        x thrust coefficient                        params/thrust-scale
  torque_scale        x propeller torque coefficient              params/torque-scale
  motor_tau_s         motor speed time constant, s                params/motor-tau-s
  motor_slew_rpm_s    motor slew-rate limit, rpm/s                params/slew-rpm_s
  idle_rpm, max_rpm   motor speed at output 0 / 1, rpm            params/idle-rpm, params/max-rpm
  rotor_inertia_kgm2  rotor (propeller + bell) inertia            params/rotor-inertia-kgm2
  drag_scale          x body/gear drag                            params/body-cda-ft2 | params/drag-scale
  rotor_drag_scale    x rotor H-force (quadrotor)                 params/rotor-drag
  servo_tau_s         servo time constant, s (agile_fixed_wing)   params/servo-tau-s
  control_scale       x surface effectiveness (agile_fixed_wing)  params/control-scale
  slipstream_scale    x slipstream at the surfaces (agile_fixed_wing) params/slipstream-scale
  aileron_scale, elevator_scale, rudder_scale   x one surface's power  params/<surface>-scale
  mass_kg             total mass, kg                              mass_balance/emptywt (patched XML)
  inertia_scale       x Ixx, Iyy, Izz                             mass_balance/ixx.. (patched XML)
  cg_x_m, cg_y_m, cg_z_m  CG offset from the nominal, body FRD, m mass_balance CG (patched XML)

Sensor knobs (see plant/sensors/models.py ``SensorConfig`` for units and defaults): every field name of
``SensorConfig``, e.g. gyro_noise_density, accel_bias_sigma, gps_delay_s, mag_declination_deg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Callable, Mapping


class PlantConfigError(ValueError):
    """Bad plant configuration: unknown knob, bad value, unknown airframe or initial state."""


@dataclass(frozen=True)
class Knob:
    name: str
    prop: str | None          # JSBSim property (None: mass-balance patch)
    scale_default: bool       # True: value multiplies the model's own default
    airframes: tuple[str, ...]
    check: Callable[[float], bool]
    doc: str
    transform: Callable[[float], float] = float


_POS = lambda v: v > 0.0  # noqa: E731
_NONNEG = lambda v: v >= 0.0  # noqa: E731
_ANY = lambda v: True  # noqa: E731
_BOTH = ("quadrotor", "agile_fixed_wing")
_FT2_PER_M2 = 10.7639104

MODEL_KNOBS: dict[str, Knob] = {k.name: k for k in (
    Knob("thrust_scale", "params/thrust-scale", False, _BOTH, _POS, "x thrust coefficient"),
    Knob("torque_scale", "params/torque-scale", False, _BOTH, _NONNEG, "x propeller torque"),
    Knob("motor_tau_s", "params/motor-tau-s", False, _BOTH, _POS, "motor time constant s"),
    Knob("motor_slew_rpm_s", "params/slew-rpm_s", False, _BOTH, _POS, "motor slew limit rpm/s"),
    Knob("idle_rpm", "params/idle-rpm", False, _BOTH, _NONNEG, "idle speed rpm"),
    Knob("max_rpm", "params/max-rpm", False, _BOTH, _POS, "maximum speed rpm"),
    Knob("rotor_inertia_kgm2", "params/rotor-inertia-kgm2", False, _BOTH, _NONNEG, "rotor inertia"),
    Knob("drag_scale", None, True, _BOTH, _NONNEG, "x body drag"),
    Knob("rotor_drag_scale", "params/rotor-drag", True, ("quadrotor",), _NONNEG, "x rotor drag"),
    Knob("servo_tau_s", "params/servo-tau-s", False, ("agile_fixed_wing",), _POS, "servo time constant s"),
    Knob("control_scale", "params/control-scale", False, ("agile_fixed_wing",), _NONNEG, "x surface power"),
    Knob("slipstream_scale", "params/slipstream-scale", False, ("agile_fixed_wing",), _NONNEG, "x slipstream"),
    Knob("aileron_scale", "params/aileron-scale", False, ("agile_fixed_wing",), _NONNEG, "x aileron power"),
    Knob("elevator_scale", "params/elevator-scale", False, ("agile_fixed_wing",), _NONNEG, "x elevator power"),
    Knob("rudder_scale", "params/rudder-scale", False, ("agile_fixed_wing",), _NONNEG, "x rudder power"),
    Knob("mass_kg", None, False, _BOTH, _POS, "mass kg"),
    Knob("inertia_scale", None, False, _BOTH, _POS, "x principal inertia"),
    Knob("cg_x_m", None, False, _BOTH, _ANY, "CG offset forward m"),
    Knob("cg_y_m", None, False, _BOTH, _ANY, "CG offset right m"),
    Knob("cg_z_m", None, False, _BOTH, _ANY, "CG offset down m"),
)}
MASS_BALANCE_KNOBS = ("mass_kg", "inertia_scale", "cg_x_m", "cg_y_m", "cg_z_m")


def _sensor_knob_names() -> tuple[str, ...]:
    from plant.sensors.models import SensorConfig
    return tuple(f.name for f in fields(SensorConfig))


def split_sets(sets: Mapping[str, float] | None, airframe: str) -> tuple[dict[str, float], dict[str, float]]:
    """Validate ``sets`` and split it into (model knobs, sensor knobs). Raises PlantConfigError."""
    model: dict[str, float] = {}
    sensor: dict[str, float] = {}
    sensor_names = _sensor_knob_names()
    for name, raw in (sets or {}).items():
        try:
            v = float(raw)
        except (TypeError, ValueError):
            raise PlantConfigError(f"--set {name}={raw!r}: value is not a number") from None
        if not math.isfinite(v):
            raise PlantConfigError(f"--set {name}={raw!r}: value must be finite")
        if name in MODEL_KNOBS:
            k = MODEL_KNOBS[name]
            if airframe not in k.airframes:
                raise PlantConfigError(f"--set {name}: knob does not apply to airframe {airframe!r}")
            if not k.check(v):
                raise PlantConfigError(f"--set {name}={v!r}: out of range ({k.doc})")
            model[name] = v
        elif name in sensor_names:
            sensor[name] = v
        else:
            valid = ", ".join(sorted(set(MODEL_KNOBS) | set(sensor_names)))
            raise PlantConfigError(f"unknown plant knob {name!r}; valid knobs: {valid}")
    return model, sensor


def apply_property_knobs(fdm, airframe: str, knobs: Mapping[str, float]) -> None:
    """Set the property-driven model knobs on a loaded FDM (before run_ic, after every reset)."""
    for name, v in knobs.items():
        k = MODEL_KNOBS[name]
        if name == "drag_scale":
            if airframe == "quadrotor":
                fdm["params/body-cda-ft2"] = fdm["params/body-cda-ft2"] * v
            else:
                fdm["params/drag-scale"] = v
        elif k.prop is not None:
            fdm[k.prop] = fdm[k.prop] * v if k.scale_default else v


def patch_mass_balance(root_el, knobs: Mapping[str, float], file: str) -> None:
    """Apply mass/inertia/CG knobs to a parsed aircraft XML (ElementTree root) in place."""
    from plant.physics.model_check import PlantModelError, length_to_m
    mb = root_el.find("mass_balance")
    if mb is None:
        raise PlantModelError(file, "no <mass_balance> to apply mass/inertia knobs to")
    if "mass_kg" in knobs:
        for pm in mb.findall("pointmass"):
            mb.remove(pm)  # the knob sets the total mass
        w = mb.find("emptywt")
        w.set("unit", "KG")
        w.text = f" {knobs['mass_kg']:.9g} "
    if "inertia_scale" in knobs:
        for tag in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"):
            el = mb.find(tag)
            if el is not None:
                el.text = f" {float(el.text) * knobs['inertia_scale']:.9g} "
    offs = [knobs.get("cg_x_m", 0.0), knobs.get("cg_y_m", 0.0), knobs.get("cg_z_m", 0.0)]
    if any(offs):
        loc = next(el for el in mb.findall("location") if el.get("name") == "CG")
        to_m = length_to_m(loc.get("unit", "IN"))
        # body FRD offset -> structural (x aft, y right, z up)
        for axis, sign, off in (("x", -1.0, offs[0]), ("y", 1.0, offs[1]), ("z", -1.0, offs[2])):
            el = loc.find(axis)
            el.text = f" {float(el.text) * to_m + sign * off:.9g} "
        loc.set("unit", "M")
