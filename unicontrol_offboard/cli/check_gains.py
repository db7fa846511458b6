"""``unicontrol check-gains AIRFRAME [--set NAME=VALUE ...] [--json]`` — Sect. 3.4 conditions."""

from __future__ import annotations

import argparse
import json

from ..airframe import AirframeError, load_airframe
from ..control.gains_check import check_conditions, closed_loop_eigenvalues
from ..missions.loader import GainOverrideError, parse_gain_value

GAIN_NAMES = ("K_pp", "K_pd", "K_v", "K_hp", "K_hi", "K_ap", "K_ad", "mu", "K_pi")


def add_parser(sub) -> None:
    p = sub.add_parser("check-gains", help="evaluate the Sect. 3.4 stability conditions for an airframe's gains",
                       description=__doc__)
    p.add_argument("airframe", help="airframe name (airframes/NAME.toml) or path to a .toml file")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE",
                   help="override a gain, named as in the paper (K_pp, K_pd, K_v, K_hp, K_hi, K_ap, K_ad); "
                        "K_ap/K_ad take a scalar or three comma-separated values (a diagonal)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def parse_gain_sets(sets: list[str]) -> dict:
    from . import UsageError

    out: dict = {}
    for item in sets:
        if "=" not in item:
            raise UsageError(f"--set {item!r}: expected NAME=VALUE")
        name, value = (s.strip() for s in item.split("=", 1))
        try:
            out[name] = parse_gain_value(name, value, GAIN_NAMES)
        except GainOverrideError as exc:
            raise UsageError(f"--set {exc}") from None
    return out


def run(args: argparse.Namespace) -> int:
    from . import UsageError

    try:
        af = load_airframe(args.airframe)
    except AirframeError as exc:
        raise UsageError(str(exc)) from None
    gains = af.gains.with_values(**parse_gain_sets(args.sets))
    conds = check_conditions(af, gains)
    eig42, eig51 = closed_loop_eigenvalues(af, gains)
    ok = all(c.holds for c in conds)
    if args.json:
        print(json.dumps({
            "airframe": af.name,
            "f_c_max_n": af.fc_max_n,
            "mass_kg": af.mass_kg,
            "passed": ok,
            "K_pi": gains.K_pi,  # the optional position integral: outside Sect. 3.4's analysis
            "conditions": [{"name": c.name, "expression": c.expression, "value": c.value, "limit": c.limit,
                            "holds": c.holds} for c in conds],
            "eigenvalues": {
                "eq42_level_flight": [[z.real, z.imag] for z in eig42],
                "eq51_hover": [[z.real, z.imag] for z in eig51],
            },
        }, indent=2, allow_nan=False, default=str))
    else:
        print(f"{af.name}: m = {af.mass_kg:g} kg, f_c,max = {af.fc_max_n:.3f} N")
        for c in conds:
            mark = "ok  " if c.holds else "FAIL"
            print(f"  [{mark}] {c.name:<11} {c.expression:<34} value {c.value:.6g}  limit {c.limit:.6g}")
        for label, eig in (("Eq 42 (level flight)", eig42), ("Eq 51 (hover)", eig51)):
            print(f"  closed-loop eigenvalues {label} at f_c,max:")
            print("    " + ", ".join(_fmt(z) for z in eig))
        if gains.K_pi:
            print(f"  note: K_pi = {gains.K_pi:g} rad/(m s), the optional position integral, is outside Sect. 3.4's "
                  "analysis (it covers the PD law); integral time K_pp/K_pi = "
                  + (f"{gains.K_pp / gains.K_pi:.3g} s" if gains.K_pp else "inf"))
        if not ok:
            print("failed: " + ", ".join(c.name for c in conds if not c.holds))
    return 0 if ok else 1


def _fmt(z: complex) -> str:
    if abs(z.imag) < 1e-12:
        return f"{z.real:.4g}"
    return f"{z.real:.4g}{'+' if z.imag >= 0 else '-'}{abs(z.imag):.4g}j"
