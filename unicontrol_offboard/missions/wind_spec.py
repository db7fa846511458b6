"""Checking a SIL wind spec (mission ``[sil] wind``, ``fly --wind``) before the plant is started.

The plant owns the wind (plant/wind.py: grammar, meaning, JSBSim) and this package may not import it, so
this is a check of the same grammar only — it turns a typo into a usage error that names the mission
file and key (or ``--wind``) instead of a plant that exits at start-up. tests/runner/test_bad_input.py
holds both to the same answers on a table of good and bad specs.

    spec := "none" | "calm" | ""  |  term ("+" term)*      (case-insensitive, blanks ignored)
    term := "steady:N:E:D" | "turb:W20[:SEV[:TYPE]]" | "gust:MAG[:PERIOD[:DUR]]"

W20 >= 0, SEV an integer 0..7, TYPE 3 or 4; MAG >= 0, PERIOD and DUR > 0; every number finite; each kind
at most once.
"""

from __future__ import annotations

import math

KINDS = "steady:N:E:D, turb:W20[:SEV[:TYPE]], gust:MAG[:PERIOD[:DUR]]"
_ARITY = {"steady": (3, 3), "turb": (1, 3), "gust": (1, 3)}


class WindSpecError(ValueError):
    """A wind spec that the plant would refuse; the message names the bad term."""


def check_wind_spec(text: str) -> str:
    """Return ``text`` unchanged if the plant accepts it as a wind spec, else raise :class:`WindSpecError`."""
    if not isinstance(text, str):
        raise WindSpecError(f"expected a string, got {type(text).__name__}")
    s = "".join(text.split()).lower()
    if s in ("", "none", "calm"):
        return text
    seen = set()
    for term in s.split("+"):
        kind, _, rest = term.partition(":")
        if kind not in _ARITY:
            raise WindSpecError(f"unknown wind term {term!r} in {text!r} (expected {KINDS}, or none)")
        if kind in seen:
            raise WindSpecError(f"wind term {kind!r} given twice in {text!r}")
        seen.add(kind)
        parts = rest.split(":") if rest else []
        lo, hi = _ARITY[kind]
        if not lo <= len(parts) <= hi:
            raise WindSpecError(f"wind term {term!r}: expected {lo}..{hi} numbers, got {len(parts)}")
        try:
            v = [float(x) for x in parts]
        except ValueError:
            raise WindSpecError(f"wind term {term!r}: not a number") from None
        if not all(math.isfinite(x) for x in v):
            raise WindSpecError(f"wind term {term!r}: numbers must be finite")
        if kind == "turb":
            if v[0] < 0.0:
                raise WindSpecError(f"wind term {term!r}: W20 must be >= 0")
            if len(v) > 1 and not (v[1] == int(v[1]) and 0 <= v[1] <= 7):
                raise WindSpecError(f"wind term {term!r}: severity must be an integer 0..7")
            if len(v) > 2 and int(v[2]) not in (3, 4):
                raise WindSpecError(f"wind term {term!r}: type must be 3 (Milspec) or 4 (Tustin)")
        elif kind == "gust" and (v[0] < 0.0 or any(x <= 0.0 for x in v[1:])):
            raise WindSpecError(f"wind term {term!r}: magnitude >= 0, period and duration > 0")
    return text
