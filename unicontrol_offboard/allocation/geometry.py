"""Constant geometry of an airframe's actuators and the column builders of Eq. (63).

Every airframe module builds its effectiveness ``B(op)`` from these columns (one column per output,
in ``airframe.outputs`` order; rows: force along f̂_b, then moment x, y, z in F_b).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from ..airframe import Airframe
from ..frames import Vec3, cross

Matrix = tuple[tuple[float, ...], ...]  # 4 rows (force, roll, pitch, yaw) × n outputs


def rotor_column(k_t: float, k_q: float, spin: int, r_cross_f: Vec3, f_hat: Vec3) -> tuple[float, ...]:
    """Eq. (58) in Eq. (63): ``[k_t, r × k_t f̂ ± k_q f̂]`` per unit u²."""
    s = spin * k_q
    return (k_t, k_t * r_cross_f[0] + s * f_hat[0], k_t * r_cross_f[1] + s * f_hat[1],
            k_t * r_cross_f[2] + s * f_hat[2])


def surface_column(c_vs2: float, arm: Vec3) -> tuple[float, ...]:
    """Eq. (60) in Eq. (63): ``[0, Σ r × c v_s² d̂]`` per degree (surface force neglected in f^c, Sect. 4.2)."""
    return (0.0, c_vs2 * arm[0], c_vs2 * arm[1], c_vs2 * arm[2])


@dataclass(frozen=True, slots=True)
class Geometry:
    """The constant part of an effectiveness: where each actuator sits and points (Table 1)."""

    n: int  # number of outputs
    f_hat: Vec3  # f̂_b
    rotor_cols: tuple[int, ...]  # output index of each rotor (airframe.rotors order)
    rotor_spin: tuple[int, ...]
    rotor_r_cross_f: tuple[Vec3, ...]  # r_j × f̂_b
    surface_cols: tuple[int, ...]
    surface_c: tuple[float, ...]
    surface_arm: tuple[Vec3, ...]  # Σ_k r_k × d̂_k (both halves of an aileron)
    flapper_col: int | None
    flapper_r_cross_f: Vec3


def make_geometry(af: Airframe, f_hat: Vec3 | None = None,
                  surface_arms: Sequence[Vec3] | None = None) -> Geometry:
    """Geometry of ``af`` (``f_hat``/``surface_arms`` override the file's, e.g. for a tilt γ)."""
    f = tuple(f_hat) if f_hat is not None else af.force_axis_b
    idx = {name: i for i, name in enumerate(af.outputs)}
    arms = tuple(surface_arms) if surface_arms is not None else tuple(s.moment_arm() for s in af.surfaces)
    fl = af.flapper
    return Geometry(
        n=len(af.outputs), f_hat=f,
        rotor_cols=tuple(idx[r.name] for r in af.rotors),
        rotor_spin=tuple(r.spin for r in af.rotors),
        rotor_r_cross_f=tuple(cross(r.position_m, f) for r in af.rotors),
        surface_cols=tuple(idx[s.name] for s in af.surfaces),
        surface_c=tuple(s.c for s in af.surfaces),
        surface_arm=arms,
        flapper_col=idx[fl.name] if fl is not None else None,
        flapper_r_cross_f=cross(fl.position_m, f) if fl is not None else (0.0, 0.0, 0.0),
    )


def require_structure(af: Airframe, kind: str, n_rotors: int | None, n_surfaces: int | None,
                      flapper: bool) -> None:
    """The airframe has the actuators its allocation equations assume (else a clear error)."""
    problems = []
    if af.kind != kind:
        problems.append(f"kind is {af.kind!r}, not {kind!r}")
    if n_rotors is not None and len(af.rotors) != n_rotors:
        problems.append(f"{len(af.rotors)} rotors, the {kind} allocation needs {n_rotors}")
    if n_surfaces is not None and len(af.surfaces) != n_surfaces:
        problems.append(f"{len(af.surfaces)} surfaces, the {kind} allocation needs {n_surfaces}")
    if (af.flapper is not None) != flapper:
        problems.append("a flapper is " + ("required" if flapper else "not expected"))
    if problems:
        raise ValueError(f"{af.source_path}: " + "; ".join(problems))


def columns_to_matrix(cols: Sequence[Sequence[float]]) -> Matrix:
    return tuple(zip(*cols))  # type: ignore[return-value]
