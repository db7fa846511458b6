"""``unicontrol allocate AIRFRAME --force F --moment MX MY MZ [--airspeed V] [--tilt-deg G] [--json]``

The actuator signals (Sect. 4) for a body force F (N, along the body force axis f̂_b) and a moment
(N·m, body FRD) in near-hover, or at the given airspeed along f̂_b. The slipstream filter is settled
and the advance ratio consistent with the speeds (steady state), so the answer does not depend on a
history. Signals are listed in the airframe's output order, with their PX4-normalised values.
"""

from __future__ import annotations

import argparse
import json
import math

from ..airframe import AirframeError, load_airframe
from ..allocation import make_allocator


def add_parser(sub) -> None:
    p = sub.add_parser("allocate", help="actuator signals for a body force and moment (Sect. 4)",
                       description=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("airframe", help="airframe name (airframes/NAME.toml) or path to a .toml file")
    p.add_argument("--force", type=float, required=True, metavar="F", help="control force f^c along f̂_b, N (≥ 0)")
    p.add_argument("--moment", type=float, nargs=3, required=True, metavar=("MX", "MY", "MZ"),
                   help="control moment m_b^c, N·m, body FRD")
    p.add_argument("--airspeed", type=float, default=0.0, metavar="V",
                   help="body velocity along f̂_b, m/s (default 0: near hover)")
    p.add_argument("--tilt-deg", type=float, default=None, metavar="G",
                   help="tilt-wing only: wing tilt γ in degrees (0 cruise … 90 hover; default: the airframe's)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from . import UsageError

    values = [("--force", args.force), ("--airspeed", args.airspeed)] + [("--moment", v) for v in args.moment]
    if args.tilt_deg is not None:
        values.append(("--tilt-deg", args.tilt_deg))
    for name, v in values:
        if not math.isfinite(v):
            raise UsageError(f"{name}: {v!r} is not a finite number")
    if args.force < 0.0:
        raise UsageError(f"--force {args.force:g}: the control force is a magnitude along f̂_b and cannot be negative")
    try:
        af = load_airframe(args.airframe)
    except AirframeError as exc:
        raise UsageError(str(exc)) from None
    alloc = make_allocator(af)
    if args.tilt_deg is not None:
        if af.kind != "tilt_wing":
            raise UsageError(f"--tilt-deg applies to a tilt-wing airframe only ({af.name} is a {af.kind})")
        try:
            alloc.set_tilt(math.radians(args.tilt_deg))
        except ValueError as exc:
            raise UsageError(f"--tilt-deg {args.tilt_deg:g}: {exc}") from None
    f_hat = alloc.force_axis_b
    v_b = tuple(args.airspeed * c for c in f_hat)
    moment = tuple(float(v) for v in args.moment)
    res = alloc.steady_state(float(args.force), moment, v_b)
    signals = [v + 0.0 for v in res.signals]  # + 0.0 turns -0.0 into 0.0 for display
    normalized = [v + 0.0 for v in res.normalized]

    if args.json:
        print(json.dumps({
            "airframe": af.name,
            "actuators": [{"name": n, "value": v, "unit": u, "normalized": z}
                          for n, v, u, z in zip(res.names, signals, res.units, normalized)],
            "commanded": {"force": res.commanded_force, "moment": list(res.commanded_moment)},
            "achieved": {"force": res.achieved_force, "moment": list(res.achieved_moment)},
            "saturated": res.saturated,
        }, allow_nan=False))
        return 0
    vec = ", ".join(f"{c:.4g}" for c in f_hat)
    print(f"{af.name}: f̂_b = [{vec}], airspeed {args.airspeed:g} m/s along f̂_b"
          + (f", wing tilt {math.degrees(alloc.gamma_rad):g} deg" if af.kind == "tilt_wing" else "")
          + " (steady state)")
    print(f"  {'output':<14} {'value':>12} {'unit':<5} {'normalized':>10}  limit")
    for n, v, u, z, sat in zip(res.names, signals, res.units, normalized, res.saturated_flags):
        print(f"  {n:<14} {v:>12.4f} {u:<5} {z:>10.4f}  {'at limit' if sat else ''}")
    for label, f, m in (("commanded", res.commanded_force, res.commanded_moment),
                        ("achieved", res.achieved_force, res.achieved_moment)):
        print(f"  {label + ':':<11} force {f:.6g} N, moment [{', '.join(f'{c + 0.0:.6g}' for c in m)}] N·m")
    line = f"  saturated: {'yes' if res.saturated else 'no'}"
    if res.feasible is not None:
        line += f", wrench feasible within limits: {'yes' if res.feasible else 'no'}"
    print(line)
    return 0
