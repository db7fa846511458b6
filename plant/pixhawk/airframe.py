"""What the software Pixhawk knows about its vehicle, read from the plant's own JSBSim model.

A real autopilot is configured for its airframe (PX4: an airframe file, the vehicle type, the geometry
and limits its controllers are tuned with); it does not read the offboard computer's model. Ours
takes those figures from the JSBSim aircraft file — an inline ``<system name="pixhawk_airframe">``
of ``pixhawk/*`` properties (airframes/jsbsim/aircraft/<name>/<name>.xml; written by
airframes/jsbsim/tools/ for the generated fixed-wing file) — never from ``airframes/*.toml``:

====================================  =========================================================
``pixhawk/mav-type``                  MAV_TYPE in its HEARTBEAT (2 quadrotor, 1 fixed wing, ...)
multicopter (Hold/Land: plant.pixhawk.nav)
``pixhawk/mass-kg``                   mass the controller is tuned for
``pixhawk/ixx-kgm2`` … ``izz-kgm2``   principal inertia
``pixhawk/kt-N_rpm2``, ``kq-Nm_rpm2`` rotor thrust and torque coefficients (T = k_t rpm²)
``pixhawk/idle-rpm``, ``max-rpm``     motor range of the normalised output (0 idle, 1 max)
``pixhawk/rotor[i]/output``           PX4 output index (0-based, ``MotorN`` of ``px4_outputs``)
``pixhawk/rotor[i]/x-m``, ``y-m``     rotor position, body FRD from the CG
``pixhawk/rotor[i]/yaw-sign``         sign of its reaction torque about +z_b (+1 or -1)
fixed wing
``pixhawk/motor[i]/output``           a throttle output
``pixhawk/surface[i]/output``         a control surface output (``ServoN``)
``pixhawk/surface[i]/axis``           the body axis it moves (0 roll, 1 pitch, 2 yaw)
``pixhawk/surface[i]/sign``           sign of the moment of a positive command about that axis
====================================  =========================================================

These are the autopilot's nominal figures: the plant's mismatch knobs (plant/physics/params.py) change the
physics, not them — as a real vehicle differs from its autopilot's configuration. A missing or bad
entry is a :class:`plant.physics.model_check.PlantModelError` naming the aircraft file and the property.
"""

from __future__ import annotations

from dataclasses import dataclass

from plant.physics.model_check import ModelInfo, PlantModelError

MULTICOPTER_TYPES = frozenset({2, 3, 13, 14, 15, 29, 35})  # quad, coaxial, hexa, octo, tri, dodeca, deca
FIXED_WING_TYPES = frozenset({1})


@dataclass(frozen=True)
class Rotor:
    output: int
    x_m: float
    y_m: float
    yaw_sign: float


@dataclass(frozen=True)
class Surface:
    output: int
    axis: int
    sign: float


@dataclass(frozen=True)
class PixhawkAirframe:
    name: str
    mav_type: int
    kind: str  # "multicopter" | "fixed_wing"
    mass_kg: float = 0.0
    inertia_kgm2: tuple[float, float, float] = (0.0, 0.0, 0.0)
    k_t: float = 0.0
    k_q: float = 0.0
    idle_rpm: float = 0.0
    max_rpm: float = 0.0
    rotors: tuple[Rotor, ...] = ()
    motors: tuple[int, ...] = ()
    surfaces: tuple[Surface, ...] = ()


class _Props:
    """The ``pixhawk/*`` properties of one aircraft file, read with checks that name the file and the property."""

    def __init__(self, info: ModelInfo):
        self.d, self.where, self.outputs = info.defaults, info.aircraft_file, info.outputs

    def get(self, key: str, positive: bool = False) -> float:
        if key not in self.d:
            raise PlantModelError(self.where, f"missing <property value=...>{key}</property> (what the software "
                                              f"Pixhawk needs: see plant/pixhawk/airframe.py)")
        v = self.d[key]
        if positive and not v > 0.0:
            raise PlantModelError(self.where, f"{key} must be > 0, not {v:g}")
        return v

    def output(self, key: str, prefix: str) -> int:
        v = self.get(key)
        i = int(v)
        if i != v or not 0 <= i < len(self.outputs) or not self.outputs[i].startswith(prefix):
            raise PlantModelError(self.where, f"{key} = {v:g} is not the index of a {prefix}N output of "
                                              f"px4_outputs {list(self.outputs)}")
        return i

    def sign(self, key: str) -> float:
        v = self.get(key)
        if v not in (1.0, -1.0):
            raise PlantModelError(self.where, f"{key} must be +1 or -1, not {v:g}")
        return v

    def count(self, prefix: str) -> int:
        n = 0
        while any(k.startswith(f"pixhawk/{prefix}[{n}]/") for k in self.d):
            n += 1
        return n


def from_model(info: ModelInfo) -> PixhawkAirframe:
    """The ``pixhawk/*`` figures of a validated model (``Plant.info``)."""
    props = _Props(info)
    mav_type = props.get("pixhawk/mav-type")
    if mav_type in MULTICOPTER_TYPES:
        return _multicopter(info.name, int(mav_type), props)
    if mav_type in FIXED_WING_TYPES:
        return _fixed_wing(info.name, int(mav_type), props)
    raise PlantModelError(props.where, f"pixhawk/mav-type {mav_type:g}: the software Pixhawk flies multicopters "
                                       f"{sorted(MULTICOPTER_TYPES)} and fixed wings {sorted(FIXED_WING_TYPES)}")


def _multicopter(name: str, mav_type: int, p: _Props) -> PixhawkAirframe:
    rotors = tuple(Rotor(p.output(f"pixhawk/rotor[{i}]/output", "Motor"), p.get(f"pixhawk/rotor[{i}]/x-m"),
                         p.get(f"pixhawk/rotor[{i}]/y-m"), p.sign(f"pixhawk/rotor[{i}]/yaw-sign"))
                   for i in range(p.count("rotor")))
    if len(rotors) < 3:
        raise PlantModelError(p.where, f"a multicopter (pixhawk/mav-type {mav_type}) needs pixhawk/rotor[0..] "
                                       f"entries for at least 3 rotors, found {len(rotors)}")
    idle, top = p.get("pixhawk/idle-rpm"), p.get("pixhawk/max-rpm", positive=True)
    if not 0.0 <= idle < top:
        raise PlantModelError(p.where, f"pixhawk/idle-rpm {idle:g} must lie in [0, pixhawk/max-rpm {top:g})")
    return PixhawkAirframe(
        name, mav_type, "multicopter", p.get("pixhawk/mass-kg", True),
        (p.get("pixhawk/ixx-kgm2", True), p.get("pixhawk/iyy-kgm2", True), p.get("pixhawk/izz-kgm2", True)),
        p.get("pixhawk/kt-N_rpm2", True), p.get("pixhawk/kq-Nm_rpm2", True), idle, top, rotors)


def _fixed_wing(name: str, mav_type: int, p: _Props) -> PixhawkAirframe:
    motors = tuple(p.output(f"pixhawk/motor[{i}]/output", "Motor") for i in range(p.count("motor")))
    surfaces = []
    for i in range(p.count("surface")):
        axis = p.get(f"pixhawk/surface[{i}]/axis")
        if axis not in (0.0, 1.0, 2.0):
            raise PlantModelError(p.where, f"pixhawk/surface[{i}]/axis must be 0, 1 or 2, not {axis:g}")
        surfaces.append(Surface(p.output(f"pixhawk/surface[{i}]/output", "Servo"), int(axis),
                                p.sign(f"pixhawk/surface[{i}]/sign")))
    if sorted(s.axis for s in surfaces) != [0, 1, 2]:
        raise PlantModelError(p.where, "a fixed wing needs one pixhawk/surface[..] per axis (roll, pitch, yaw)")
    return PixhawkAirframe(name, mav_type, "fixed_wing", motors=motors, surfaces=tuple(surfaces))
