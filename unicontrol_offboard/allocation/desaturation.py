"""Limits for square (exactly actuated) allocations: sequential desaturation with axis priority as data.

The wrench is ``w = [f, m_x, m_y, m_z]`` (force along f̂_b, moment FRD); the variables are the
effectiveness variables ``x`` (u² for propellers, degrees for surfaces, thrust for a flapper) with box
limits ``lo ≤ x ≤ hi``. With ``B x = w`` square and invertible, ``x = B⁻¹ w = Σ_a w_a c_a`` where
``c_a`` is column ``a`` of ``B⁻¹`` (passed as the rows of ``B⁻¹``).

Strategy (ours; in the spirit of PX4's sequential desaturation, written from its description):

1. If ``B⁻¹ w`` is inside the box it is the answer (nothing saturates).
2. Otherwise build ``x`` group by group in the order of ``priority`` (default: thrust, then roll and
   pitch together, then yaw):

   * the first group must be the force axis alone: the force is clamped to the interval of forces
     ``F`` for which ``F c_0`` lies inside the box (a rotor cannot go below idle or above maximum);
   * every later group ``g`` adds ``α_g Σ_{a∈g} w_a c_a`` with the largest ``α_g ∈ [0, 1]`` that keeps
     ``x`` in the box. Scaling the axes of one group together keeps their ratio (for roll and pitch:
     the direction of the tilt moment).

Because ``B`` is square, ``x`` is unique for a wrench, so this is the exact lexicographic optimum of
"keep the higher-priority axes, then as much of the next group as fits (in its commanded direction)".
The achieved wrench ``B x`` is returned by the caller beside the commanded one.

**Air mode** (option; in the spirit of PX4's multicopter mixer, which gives roll and pitch precedence
over collective thrust): when the roll/pitch group does not fit at the commanded force, the force may be
moved within its interval — lowered at the top, raised at the bottom — by the least amount that lets the
largest share α of the roll/pitch moment fit. A quadrotor finishing a flip commands full thrust to stop
its fall; with the force kept at maximum it would have no differential thrust left to stop its roll.
"""

from __future__ import annotations

import math
from typing import Sequence

DEFAULT_AXIS_PRIORITY: tuple[tuple[int, ...], ...] = ((0,), (1, 2), (3,))
AXIS_NAMES = ("force", "roll", "pitch", "yaw")


def check_priority(priority: Sequence[Sequence[int]]) -> tuple[tuple[int, ...], ...]:
    """Validate an axis priority: groups of wrench axes 0..3, each axis once, force axis alone first."""
    groups = tuple(tuple(int(a) for a in g) for g in priority)
    flat = sorted(a for g in groups for a in g)
    if flat != [0, 1, 2, 3] or any(not g for g in groups):
        raise ValueError(f"axis priority {priority!r} must list the axes 0..3 exactly once, in non-empty groups")
    if groups[0] != (0,):
        raise ValueError(f"axis priority {priority!r}: the first group must be the force axis (0,) alone")
    return groups


def force_interval(c0: Sequence[float], lo: Sequence[float], hi: Sequence[float]) -> tuple[float, float]:
    """Forces ``F`` with ``lo ≤ F·c0 ≤ hi`` (an empty interval ``lo > hi`` when there is none)."""
    f_lo, f_hi = -math.inf, math.inf
    for ci, a, b in zip(c0, lo, hi):
        if ci > 0.0:
            t, u = a / ci, b / ci
        elif ci < 0.0:
            t, u = b / ci, a / ci
        elif a > 0.0 or b < 0.0:
            return 1.0, -1.0
        else:
            continue
        if t > f_lo:
            f_lo = t
        if u < f_hi:
            f_hi = u
    return f_lo, f_hi


def max_step(x: Sequence[float], d: Sequence[float], lo: Sequence[float], hi: Sequence[float]) -> float:
    """Largest ``α ∈ [0, 1]`` with ``lo ≤ x + α d ≤ hi`` (``x`` inside the box)."""
    alpha = 1.0
    for xi, di, a, b in zip(x, d, lo, hi):
        if di > 0.0:
            room = (b - xi) / di
        elif di < 0.0:
            room = (a - xi) / di
        else:
            continue
        if room < alpha:
            alpha = room if room > 0.0 else 0.0
    return alpha


def sequential_desaturation(binv_rows: Sequence[Sequence[float]], w: Sequence[float],
                            lo: Sequence[float], hi: Sequence[float],
                            priority: tuple[tuple[int, ...], ...] = DEFAULT_AXIS_PRIORITY,
                            x: Sequence[float] | None = None, f_interval: tuple[float, float] | None = None,
                            airmode: bool = False) -> tuple[tuple[float, ...], bool]:
    """``(x, limited)``: the allocation of ``w`` within ``[lo, hi]`` by the strategy above.

    ``binv_rows[i]`` is row ``i`` of ``B⁻¹`` (``binv_rows[i][a]``: variable ``i`` for a unit wrench on
    axis ``a``). ``limited`` is False when the exact solution ``B⁻¹ w`` was already inside the box.
    ``x`` (the exact solution) and ``f_interval`` (:func:`force_interval` of column 0) may be passed
    when the caller has them.
    """
    w0, w1, w2, w3 = w
    if x is None:
        x = [r[0] * w0 + r[1] * w1 + r[2] * w2 + r[3] * w3 for r in binv_rows]
    for xi, a, b in zip(x, lo, hi):
        if xi < a or xi > b:
            break
    else:
        return tuple(x), False
    f_lo, f_hi = f_interval or force_interval([r[0] for r in binv_rows], lo, hi)
    if f_lo > f_hi:  # no force keeps every actuator in its box: clip (cannot happen for sane data)
        return tuple([a if xi < a else b if xi > b else xi for xi, a, b in zip(x, lo, hi)]), True
    f = f_lo if w0 < f_lo else f_hi if w0 > f_hi else w0
    c0 = [r[0] for r in binv_rows]
    xs = [ci * f for ci in c0]
    for gi, group in enumerate(priority[1:]):
        if len(group) == 1:
            a = group[0]
            wa = w[a]
            if not wa:
                continue
            d = [r[a] * wa for r in binv_rows]
        elif len(group) == 2:
            a, b = group
            wa, wb = w[a], w[b]
            d = [r[a] * wa + r[b] * wb for r in binv_rows]
        else:
            d = [sum([r[a] * w[a] for a in group]) for r in binv_rows]
        alpha = max_step(xs, d, lo, hi)
        if airmode and gi == 0 and alpha < 1.0:
            alpha, f_new = _shift_force(c0, d, lo, hi, f, f_lo, f_hi, alpha)
            xs = [xi + ci * (f_new - f) for xi, ci in zip(xs, c0)]
            f = f_new
        if alpha > 0.0:
            xs = [xi + alpha * di for xi, di in zip(xs, d)]
    # round-off can leave a variable a hair outside its box
    return tuple([a if xi < a else b if xi > b else xi for xi, a, b in zip(xs, lo, hi)]), True


def _force_interval_at(c0, d, lo, hi, alpha, f_min, f_max) -> tuple[float, float]:
    """Forces ``F ∈ [f_min, f_max]`` with ``lo ≤ F c0 + α d ≤ hi`` (empty: lower > upper)."""
    a_lo, a_hi = f_min, f_max
    for ci, di, a, b in zip(c0, d, lo, hi):
        u, v = a - alpha * di, b - alpha * di
        if ci > 0.0:
            t, s = u / ci, v / ci
        elif ci < 0.0:
            t, s = v / ci, u / ci
        elif u > 0.0 or v < 0.0:
            return 1.0, 0.0
        else:
            continue
        if t > a_lo:
            a_lo = t
        if s < a_hi:
            a_hi = s
    return a_lo, a_hi


def _shift_force(c0, d, lo, hi, f, f_min, f_max, alpha0, iterations: int = 20) -> tuple[float, float]:
    """Air mode: the largest ``α ∈ [α0, 1]`` for which some force in ``[f_min, f_max]`` fits, and the such
    force nearest to ``f``. Feasibility is monotone in α (the set of (α, F) is convex and holds (α0, f)),
    so bisection finds it."""
    def nearest(a):
        lo_f, hi_f = _force_interval_at(c0, d, lo, hi, a, f_min, f_max)
        return None if lo_f > hi_f else (lo_f if f < lo_f else hi_f if f > hi_f else f)

    g = nearest(1.0)
    if g is not None:
        return 1.0, g
    a_ok, a_bad = alpha0, 1.0
    for _ in range(iterations):
        mid = 0.5 * (a_ok + a_bad)
        if nearest(mid) is not None:
            a_ok = mid
        else:
            a_bad = mid
    g = nearest(a_ok)
    return (a_ok, g) if g is not None else (alpha0, f)


def at_limit_flags(x: Sequence[float], lo: Sequence[float], hi: Sequence[float],
                   rel_tol: float = 1e-9) -> tuple[bool, ...]:
    """Per variable: is it sitting on one of its limits (within ``rel_tol`` of its range)?"""
    out = []
    for xi, a, b in zip(x, lo, hi):
        tol = rel_tol * (b - a)
        out.append(xi - a <= tol or b - xi <= tol)
    return tuple(out)
