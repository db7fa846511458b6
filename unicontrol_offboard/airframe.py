"""Airframe data: the TOML files in ``airframes/`` loaded into frozen, validated dataclasses.

Every numeric parameter in a file is written as ``{ value = ..., unit = "...", source = "..." }``.
The loader checks, for every key, that it is known, present, of the right shape and type, that its
``unit`` is exactly the unit this code expects (so a file in the wrong unit fails instead of flying),
that its value is in range, and that it names a source. Errors raise :class:`AirframeError`, whose
message names the file and the dotted key.

Derived figures (maximum propeller speed from the thrust:weight ratio of Table 2, the maximum
control force ``f_c,max``) are computed here, once.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from unicontrol_data import airframes_dir

from .frames import GRAVITY_M_S2, Mat3, Vec3

AIRFRAMES_DIR = airframes_dir()  # the bundled airframes (unicontrol_data)
KINDS = ("quadrotor", "agile_fixed_wing", "tailsitter", "flapping_wing", "tilt_wing")
RHO_SEA_LEVEL_KG_M3 = 1.225


class AirframeError(ValueError):
    """A malformed airframe file; the message names the file and the key."""

    def __init__(self, path: Path | str, key: str, problem: str):
        self.path, self.key, self.problem = str(path), key, problem
        super().__init__(f"{path}: {key}: {problem}")


# --------------------------------------------------------------------------------------------
# dataclasses


@dataclass(frozen=True)
class Rotor:
    name: str
    position_m: Vec3
    spin: int  # +1: reaction torque is +k_q·f̂_b (Eq. 58b sign), -1: -k_q·f̂_b
    px4_function: str


@dataclass(frozen=True)
class SurfaceForce:
    position_m: Vec3  # r_j, from the centre of mass to where the surface force acts
    direction: Vec3  # d̂_j, direction of the force for a positive deflection


@dataclass(frozen=True)
class Surface:
    name: str
    c: float  # c_j, N/(deg·m²/s²) — Eq. (60)
    forces: tuple[SurfaceForce, ...]
    max_deflection_deg: float
    slipstream_rotor: str | None  # rotor whose slipstream washes this surface (Eq. 61)
    px4_function: str

    def moment_arm(self) -> Vec3:
        """Σ r × d̂ over the surface's forces: moment per (c·v_s²·deg)."""
        mx = my = mz = 0.0
        for f in self.forces:
            r, d = f.position_m, f.direction
            mx += r[1] * d[2] - r[2] * d[1]
            my += r[2] * d[0] - r[0] * d[2]
            mz += r[0] * d[1] - r[1] * d[0]
        return (mx, my, mz)


@dataclass(frozen=True)
class Propeller:
    radius_m: float
    k_t_poly: tuple[float, ...]  # k_t(J) = Σ c_n J^n, N/RPM²
    k_q_poly: tuple[float, ...]  # k_q(J), N·m/RPM²
    idle_rpm: float
    max_rpm: float  # derived from thrust:weight (Table 2)
    j_max: float  # advance-ratio bound of Sect. 4.1.1

    def k_t(self, j: float = 0.0) -> float:
        return _poly(self.k_t_poly, j)

    def k_q(self, j: float = 0.0) -> float:
        return _poly(self.k_q_poly, j)

    @property
    def disk_area_m2(self) -> float:
        return math.pi * self.radius_m * self.radius_m


@dataclass(frozen=True)
class Flapper:
    """Flapping surface, Eq. (62): mean thrust g(f) = k_f·f² for f ≥ 0 (see airframes/flapping_wing.toml)."""

    name: str
    position_m: Vec3
    k_f: float  # N/Hz²
    stroke_radius_m: float  # radius of the disk the flapping wings sweep (slipstream, Eq. 61)
    min_hz: float
    max_hz: float
    px4_function: str

    def g(self, freq_hz: float) -> float:
        f = max(0.0, freq_hz)
        return self.k_f * f * f

    def g_inv(self, thrust_n: float) -> float:
        return math.sqrt(max(0.0, thrust_n) / self.k_f)


@dataclass(frozen=True)
class Gains:
    """Table 3. ``K_ap`` and ``K_ad`` are 3×3 (row-major tuples)."""

    K_pp: float
    K_pd: float
    K_ap: Mat3
    K_ad: Mat3
    K_v: float
    K_hp: float
    K_hi: float
    mu: float = 1.0
    height_integral_limit_m_s: float = 2.0  # |∫Δh dt| bound (anti-windup clamp)
    theta_max_deg: float = 45.0
    # extension beyond the paper (default off): integral of the position error in Eq. (6), see
    # control/position.py. K_pi = 0 is the paper's PD law.
    K_pi: float = 0.0
    position_integral_limit_m_s: float = 5.0  # per-axis |∫Δp dt| bound (anti-windup clamp)

    def with_values(self, **kw: Any) -> "Gains":
        """A copy with some gains changed; K_ap/K_ad accept a scalar, 3-vector or 3×3."""
        for k in ("K_ap", "K_ad"):
            if k in kw:
                kw[k] = as_matrix3(kw[k], k)
        return replace(self, **kw)


@dataclass(frozen=True)
class AeroModel:
    """Force model used by the force controller (Eq. 11). kind: none | drag | lift_drag."""

    kind: str
    params: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Airframe:
    name: str
    kind: str
    description: str
    mav_type: int
    mass_kg: float
    inertia_kg_m2: Mat3
    force_axis_b: Vec3  # f̂_b (tilt-wing: at the default tilt)
    thrust_to_weight: float
    fc_max_n: float
    rotors: tuple[Rotor, ...]
    surfaces: tuple[Surface, ...]
    propeller: Propeller | None
    flapper: Flapper | None
    outputs: tuple[str, ...]  # PX4 output order (output i ← outputs[i])
    motor_normalization: str
    gains: Gains
    aero: AeroModel
    tilt_deg: float | None  # tilt-wing: default wing tilt γ
    source_path: str

    def output_function(self, name: str) -> str:
        for r in self.rotors:
            if r.name == name:
                return r.px4_function
        for s in self.surfaces:
            if s.name == name:
                return s.px4_function
        if self.flapper is not None and self.flapper.name == name:
            return self.flapper.px4_function
        raise KeyError(name)

    @property
    def weight_n(self) -> float:
        return self.mass_kg * GRAVITY_M_S2


def _poly(coeffs: tuple[float, ...], x: float) -> float:
    acc = 0.0
    for c in reversed(coeffs):
        acc = acc * x + c
    return acc


def as_matrix3(value: Any, key: str = "gain") -> Mat3:
    """Scalar → s·1, 3-vector → diag, 3×3 → itself (as tuples)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        v = float(value)
        return ((v, 0.0, 0.0), (0.0, v, 0.0), (0.0, 0.0, v))
    try:
        seq = [list(r) if hasattr(r, "__len__") else r for r in value]
    except TypeError:
        raise ValueError(f"{key}: expected a scalar, a 3-vector or a 3×3 matrix") from None
    if len(seq) == 3 and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in seq):
        a, b, c = (float(x) for x in seq)
        return ((a, 0.0, 0.0), (0.0, b, 0.0), (0.0, 0.0, c))
    if len(seq) == 3 and all(isinstance(r, list) and len(r) == 3 for r in seq):
        rows = tuple(tuple(float(x) for x in r) for r in seq)
        return rows  # type: ignore[return-value]
    raise ValueError(f"{key}: expected a scalar, a 3-vector or a 3×3 matrix")


# --------------------------------------------------------------------------------------------
# loading


class _Table:
    """A TOML table that remembers which keys were read, so unknown keys can be reported."""

    def __init__(self, data: Any, path: Path, prefix: str):
        if not isinstance(data, dict):
            raise AirframeError(path, prefix or "<root>", f"expected a table, got {type(data).__name__}")
        self.data, self.path, self.prefix, self.used = data, path, prefix, set()

    def key(self, k: str) -> str:
        return f"{self.prefix}.{k}" if self.prefix else k

    def has(self, k: str) -> bool:
        return k in self.data

    def raw(self, k: str, default: Any = ...) -> Any:
        if k not in self.data:
            if default is ...:
                raise AirframeError(self.path, self.key(k), "missing")
            return default
        self.used.add(k)
        return self.data[k]

    def tables(self, k: str, default: Any = ...) -> list:
        """An array of tables (``[[k]]``); each item is then read as a :class:`_Table`."""
        v = self.raw(k, default)
        if not isinstance(v, list):
            raise AirframeError(self.path, self.key(k), f"expected an array of tables [[{k}]], got {type(v).__name__}")
        return v

    def sub(self, k: str) -> "_Table":
        return _Table(self.raw(k), self.path, self.key(k))

    def string(self, k: str, default: Any = ..., choices: tuple[str, ...] | None = None) -> str:
        v = self.raw(k, default)
        if not isinstance(v, str):
            raise AirframeError(self.path, self.key(k), f"expected a string, got {type(v).__name__}")
        if choices is not None and v not in choices:
            raise AirframeError(self.path, self.key(k), f"{v!r} is not one of {', '.join(choices)}")
        return v

    def integer(self, k: str, lo: int, hi: int, default: Any = ...) -> int:
        v = self.raw(k, default)
        if not isinstance(v, int) or isinstance(v, bool):
            raise AirframeError(self.path, self.key(k), f"expected an integer, got {type(v).__name__}")
        if not lo <= v <= hi:
            raise AirframeError(self.path, self.key(k), f"{v} is outside [{lo}, {hi}]")
        return v

    def param(self, k: str, unit: str, shape: str = "scalar", lo: float = -math.inf, hi: float = math.inf,
              default: Any = ...) -> Any:
        """A ``{value, unit, source}`` parameter. shape: scalar | vec3 | mat3 | list | gain3."""
        if k not in self.data and default is not ...:
            return default
        t = self.sub(k)
        key = t.prefix
        value = t.raw("value")
        got_unit = t.string("unit")
        if got_unit != unit:
            raise AirframeError(self.path, key + ".unit", f"expected {unit!r}, got {got_unit!r}")
        src = t.string("source")
        if not src.strip():
            raise AirframeError(self.path, key + ".source", "empty: every value names its source")
        t.done()
        nums = _numbers(value, self.path, key + ".value", shape)
        for x in nums:
            if not math.isfinite(x) or not lo <= x <= hi:
                raise AirframeError(self.path, key + ".value", f"{x!r} is outside [{lo}, {hi}]")
        if shape == "scalar":
            return float(value)
        if shape == "vec3":
            return tuple(float(x) for x in value)
        if shape == "list":
            return tuple(float(x) for x in value)
        if shape == "mat3":
            return tuple(tuple(float(x) for x in r) for r in value)
        if shape == "gain3":
            return as_matrix3(value, key)
        raise AssertionError(shape)

    def done(self) -> None:
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            raise AirframeError(self.path, self.key(unknown[0]), "unknown key")


def _numbers(value: Any, path: Path, key: str, shape: str) -> list[float]:
    def is_num(x: Any) -> bool:
        return isinstance(x, (int, float)) and not isinstance(x, bool)

    if shape == "scalar":
        if not is_num(value):
            raise AirframeError(path, key, f"expected a number, got {type(value).__name__}")
        return [float(value)]
    if shape == "vec3":
        if not (isinstance(value, list) and len(value) == 3 and all(is_num(x) for x in value)):
            raise AirframeError(path, key, "expected a list of 3 numbers")
        return [float(x) for x in value]
    if shape == "list":
        if not (isinstance(value, list) and value and all(is_num(x) for x in value)):
            raise AirframeError(path, key, "expected a non-empty list of numbers")
        return [float(x) for x in value]
    if shape == "mat3":
        if not (isinstance(value, list) and len(value) == 3
                and all(isinstance(r, list) and len(r) == 3 and all(is_num(x) for x in r) for r in value)):
            raise AirframeError(path, key, "expected a 3×3 list of numbers")
        return [float(x) for r in value for x in r]
    if shape == "gain3":
        if is_num(value):
            return [float(value)]
        try:
            m = as_matrix3(value, key)
        except ValueError as exc:
            raise AirframeError(path, key, str(exc).split(": ", 1)[-1]) from None
        return [x for r in m for x in r if x != 0.0] or [0.0]
    raise AssertionError(shape)


def _unit_vector(v: Vec3, path: Path, key: str) -> Vec3:
    n = math.sqrt(sum(x * x for x in v))
    if abs(n - 1.0) > 1e-6:
        raise AirframeError(path, key, f"expected a unit vector, |v| = {n:.6g}")
    return v


def load_airframe(name_or_path: str | Path) -> Airframe:
    """Load a bundled airframe by name (``airframes/<name>.toml``), or a ``.toml`` file by path, and validate it."""
    p = Path(name_or_path)
    if p.suffix != ".toml":
        p = AIRFRAMES_DIR / f"{name_or_path}.toml"
    if not p.is_file():
        known = ", ".join(sorted(x.stem for x in AIRFRAMES_DIR.glob("*.toml")))
        raise AirframeError(p, "<file>", f"no such airframe file (known airframes: {known})")
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise AirframeError(p, "<syntax>", str(exc)) from None
    except UnicodeDecodeError as exc:
        raise AirframeError(p, "<file>", f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    return _parse(data, p)


def _parse(data: dict, path: Path) -> Airframe:
    """The file's tables, one function per section, read in this order (the first error is the one raised);
    then no table or key may be left unread."""
    root = _Table(data, path, "")
    name, kind, description, mav_type = _meta(root.sub("airframe"))
    mass, inertia, tw, f_axis, tilt_deg = _body(root.sub("body"), kind)
    rotors = _rotors(root, path)
    prop = _propeller(root, rotors, tw * mass * GRAVITY_M_S2)
    surfaces = _surfaces(root, path, {r.name for r in rotors})
    flapper = _flapper(root.sub("flapper")) if root.has("flapper") else None
    fc_max = _fc_max(path, prop, len(rotors), flapper)
    outputs, norm = _outputs(root.sub("outputs"), rotors, surfaces, flapper)
    gains = _gains(root.sub("gains"))
    aero = _aero(root.sub("aero"))
    root.done()
    return Airframe(
        name=name, kind=kind, description=description, mav_type=mav_type, mass_kg=mass,
        inertia_kg_m2=inertia, force_axis_b=f_axis, thrust_to_weight=tw, fc_max_n=fc_max,
        rotors=rotors, surfaces=surfaces, propeller=prop, flapper=flapper,
        outputs=outputs, motor_normalization=norm, gains=gains, aero=aero,
        tilt_deg=tilt_deg, source_path=str(path),
    )


def _meta(meta: _Table) -> tuple[str, str, str, int]:
    """``[airframe]``: name, kind, description, MAVLink vehicle type."""
    name = meta.string("name")
    kind = meta.string("kind", choices=KINDS)
    description = meta.string("description")
    mav_type = meta.integer("mav_type", 0, 255)
    meta.done()
    return name, kind, description, mav_type


def _body(body: _Table, kind: str):
    """``[body]``: mass, inertia (symmetric, positive diagonal), thrust:weight (Table 2) and the force axis f̂_b —
    for a tilt-wing, from its default tilt γ (Table 1: [cos γ, 0, −sin γ])."""
    path = body.path
    mass = body.param("mass", "kg", lo=1e-3, hi=5000.0)
    inertia = body.param("inertia", "kg m^2", "mat3", lo=-1e4, hi=1e4)
    for i in range(3):
        if not inertia[i][i] > 0.0:
            raise AirframeError(path, "body.inertia.value", "diagonal must be positive")
        for j in range(3):
            if abs(inertia[i][j] - inertia[j][i]) > 1e-12:
                raise AirframeError(path, "body.inertia.value", "must be symmetric")
    tw = body.param("thrust_to_weight", "-", lo=1.0, hi=20.0)
    tilt_deg = None
    if kind == "tilt_wing":
        tilt_deg = body.param("tilt", "deg", lo=0.0, hi=90.0)
        g = math.radians(tilt_deg)
        f_axis = (math.cos(g), 0.0, -math.sin(g))
    else:
        f_axis = _unit_vector(body.param("force_axis", "-", "vec3", lo=-1, hi=1), path, "body.force_axis.value")
    body.done()
    return mass, inertia, tw, f_axis, tilt_deg


def _rotors(root: _Table, path: Path) -> tuple[Rotor, ...]:
    """``[[rotor]]``: position, spin direction (Eq. 58b's sign) and PX4 output function of each."""
    rotors: list[Rotor] = []
    for i, r in enumerate(root.tables("rotor", [])):
        t = _Table(r, path, f"rotor[{i}]")
        rotors.append(Rotor(
            name=t.string("name"),
            position_m=t.param("position", "m", "vec3", lo=-50, hi=50),
            spin=t.integer("spin", -1, 1),
            px4_function=t.string("px4_function"),
        ))
        if rotors[-1].spin == 0:
            raise AirframeError(path, f"rotor[{i}].spin", "must be +1 or -1")
        t.done()
    return tuple(rotors)


def _propeller(root: _Table, rotors: tuple[Rotor, ...], max_thrust_n: float) -> Propeller | None:
    """``[propeller]`` (needed exactly when there are rotors): k_t(J), k_q(J) (Eq. 58), idle speed, the J bound of
    Sect. 4.1.1; the maximum speed follows from Table 2's thrust:weight (``max_thrust_n``, shared by the rotors)."""
    path = root.path
    if not root.has("propeller"):
        if rotors:
            raise AirframeError(path, "propeller", "missing (the airframe has rotors)")
        return None
    t = root.sub("propeller")
    radius = t.param("radius", "m", lo=0.01, hi=10.0)
    k_t_poly = t.param("k_t", "N/RPM^2", "list", lo=-1.0, hi=1.0)
    k_q_poly = t.param("k_q", "N m/RPM^2", "list", lo=-1.0, hi=1.0)
    idle = t.param("idle_speed", "RPM", lo=0.0, hi=1e5)
    j_max = t.param("j_max", "-", lo=0.0, hi=2.0)
    t.done()
    if not rotors:
        raise AirframeError(path, "rotor", "a [propeller] needs at least one [[rotor]]")
    if not _poly(k_t_poly, 0.0) > 0.0:
        raise AirframeError(path, "propeller.k_t.value", "k_t(J=0) must be positive")
    max_rpm = math.sqrt(max_thrust_n / len(rotors) / _poly(k_t_poly, 0.0))
    if not idle < max_rpm:
        raise AirframeError(path, "propeller.idle_speed.value", f"{idle} ≥ maximum speed {max_rpm:.0f} RPM")
    return Propeller(radius, k_t_poly, k_q_poly, idle, max_rpm, j_max)


def _surfaces(root: _Table, path: Path, rotor_names: set[str]) -> tuple[Surface, ...]:
    """``[[surface]]``: c (Eq. 60), the forces it makes (where, which way), its deflection limit and the rotor
    whose slipstream washes it (Eq. 61)."""
    surfaces: list[Surface] = []
    for i, s in enumerate(root.tables("surface", [])):
        t = _Table(s, path, f"surface[{i}]")
        forces = []
        for k, f in enumerate(t.tables("force")):
            ft = _Table(f, path, f"surface[{i}].force[{k}]")
            pos = ft.param("position", "m", "vec3", lo=-50, hi=50)
            d = _unit_vector(ft.param("direction", "-", "vec3", lo=-1, hi=1), path,
                             f"surface[{i}].force[{k}].direction.value")
            ft.done()
            forces.append(SurfaceForce(pos, d))
        slip = t.string("slipstream_rotor", default="") or None
        if slip is not None and slip not in rotor_names:
            raise AirframeError(path, f"surface[{i}].slipstream_rotor", f"no rotor named {slip!r}")
        surfaces.append(Surface(
            name=t.string("name"),
            c=t.param("c", "N/(deg m^2/s^2)", lo=0.0, hi=10.0),
            forces=tuple(forces),
            max_deflection_deg=t.param("max_deflection", "deg", lo=1.0, hi=90.0),
            slipstream_rotor=slip,
            px4_function=t.string("px4_function"),
        ))
        t.done()
    return tuple(surfaces)


def _flapper(t: _Table) -> Flapper:
    """``[flapper]``: the flapping surface of Eq. (62), mean thrust k_f·f² between two frequencies."""
    flapper = Flapper(
        name=t.string("name"),
        position_m=t.param("position", "m", "vec3", lo=-50, hi=50),
        k_f=t.param("k_f", "N/Hz^2", lo=1e-9, hi=10.0),
        stroke_radius_m=t.param("stroke_radius", "m", lo=0.005, hi=5.0),
        min_hz=t.param("min_frequency", "Hz", lo=0.0, hi=200.0),
        max_hz=t.param("max_frequency", "Hz", lo=0.0, hi=200.0),
        px4_function=t.string("px4_function"),
    )
    t.done()
    if not flapper.min_hz < flapper.max_hz:
        raise AirframeError(t.path, "flapper.max_frequency.value", "must exceed min_frequency")
    return flapper


def _fc_max(path: Path, prop: Propeller | None, n_rotors: int, flapper: Flapper | None) -> float:
    """The largest control force f_c,max: every rotor at its maximum speed, or the flapper at its maximum
    frequency."""
    if prop is not None:
        return prop.k_t(0.0) * prop.max_rpm ** 2 * n_rotors
    if flapper is not None:
        return flapper.g(flapper.max_hz)
    raise AirframeError(path, "propeller", "an airframe needs a [propeller] or a [flapper]")


def _outputs(out: _Table, rotors, surfaces, flapper) -> tuple[tuple[str, ...], str]:
    """``[outputs]``: the PX4 output order (each actuator once) and the motor normalisation."""
    order = out.raw("order")
    known = [r.name for r in rotors] + [s.name for s in surfaces] + ([flapper.name] if flapper else [])
    if not (isinstance(order, list) and all(isinstance(x, str) for x in order)):
        raise AirframeError(out.path, "outputs.order", "expected a list of actuator names")
    if sorted(order) != sorted(known):
        raise AirframeError(out.path, "outputs.order", f"must list each actuator once: {', '.join(known)}")
    norm = out.string("motor_normalization", choices=("linear_in_speed",))
    out.done()
    return tuple(order), norm


def _gains(gt: _Table) -> Gains:
    """``[gains]``: Table 3's gains, and the clamps and the optional position integral beyond the paper."""
    gains = Gains(
        K_pp=gt.param("K_pp", "rad/m", lo=0.0, hi=10.0),
        K_pd=gt.param("K_pd", "rad/(m/s)", lo=0.0, hi=10.0),
        K_ap=gt.param("K_ap", "(rad/s^2)/rad", "gain3", lo=-1e4, hi=1e4),
        K_ad=gt.param("K_ad", "(rad/s^2)/(rad/s)", "gain3", lo=-1e4, hi=1e4),
        K_v=gt.param("K_v", "(m/s^2)/(m/s)", lo=0.0, hi=100.0),
        K_hp=gt.param("K_hp", "(m/s^2)/m", lo=0.0, hi=100.0),
        K_hi=gt.param("K_hi", "(m/s^2)/(m s)", lo=0.0, hi=100.0),
        mu=gt.param("mu", "-", lo=0.0, hi=1.0),
        height_integral_limit_m_s=gt.param("height_integral_limit", "m s", lo=0.0, hi=1e3),
        theta_max_deg=gt.param("theta_max", "deg", lo=0.0, hi=90.0),
        K_pi=gt.param("K_pi", "rad/(m s)", lo=0.0, hi=10.0, default=0.0),
        position_integral_limit_m_s=gt.param("position_integral_limit", "m s", lo=0.0, hi=1e3, default=5.0),
    )
    gt.done()
    return gains


def _aero(at: _Table) -> AeroModel:
    """``[aero]``: the force model f_b^aero of Eq. (11) — none, drag, or lift and drag."""
    akind = at.string("model", choices=("none", "drag", "lift_drag"))
    params: dict[str, float] = {}
    if akind == "drag":
        params["cd_area_m2"] = at.param("cd_area", "m^2", lo=0.0, hi=100.0)
    elif akind == "lift_drag":
        params["wing_area_m2"] = at.param("wing_area", "m^2", lo=1e-4, hi=1e3)
        params["lift_slope_per_rad"] = at.param("lift_slope", "1/rad", lo=0.0, hi=10.0)
        params["stall_angle_rad"] = math.radians(at.param("stall_angle", "deg", lo=1.0, hi=60.0))
        params["cd0"] = at.param("cd0", "-", lo=0.0, hi=1.0)
        params["cd90"] = at.param("cd90", "-", lo=0.0, hi=5.0)
        params["side_cd_area_m2"] = at.param("side_cd_area", "m^2", lo=0.0, hi=1e3)
    at.done()
    return AeroModel(akind, params)
