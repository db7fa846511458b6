"""The wind spec grammar of the SIL plant (``--wind``, a mission's ``[sil] wind``): text → :class:`WindSpec`.

Pure parsing; what the terms do to JSBSim is the plant's (``plant/physics/wind.py``, ``WindDriver``).

Grammar of a wind spec (case-insensitive, blanks ignored; speeds in m/s)::

    spec := "none" | ""  |  term ("+" term)*
    term := "steady:N:E:D"           steady wind: velocity of the air mass in NED (the direction
                                      it blows TOWARD; "steady:0:3:0" is a 3 m/s westerly)
          | "turb:W20[:SEV[:TYPE]]"  Dryden turbulence of JSBSim (FGWinds): W20 = wind speed at
                                      20 ft AGL (MIL-F-8785C low-altitude input,
                                      sigma_w = 0.1 W20); SEV = severity 1..7 (default from W20:
                                      <= 7.62 m/s (25 fps) -> 3 "light", <= 15.24 m/s (50 fps)
                                      -> 4 "moderate", above -> 6 "severe"); TYPE = JSBSim
                                      atmosphere/turb-type 3 (Milspec Dryden, default) or
                                      4 (Tustin Dryden)
          | "gust:MAG[:PERIOD[:DUR]]" discrete gusts of MAG m/s, JSBSim's 1-cosine gust in the
                                      local NED frame, random horizontal direction, one every
                                      PERIOD s on average (exponential intervals, default 10 s),
                                      each DUR s long (default 3 s: 1/3 rise, 1/3 hold, 1/3 decay)

Examples: ``none``, ``steady:3:0:0``, ``turb:3``, ``steady:3:0:0+turb:6+gust:2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

FPS_PER_M_S = 1.0 / 0.3048


class WindSpecError(ValueError):
    """A wind spec string that does not follow the grammar (message names the bad term)."""


@dataclass(frozen=True)
class WindSpec:
    steady_ned_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    turb_w20_m_s: float = 0.0
    turb_severity: int = 0
    turb_type: int = 3
    gust_m_s: float = 0.0
    gust_period_s: float = 10.0
    gust_duration_s: float = 3.0

    @property
    def has_turbulence(self) -> bool:
        return self.turb_w20_m_s > 0.0 and self.turb_severity > 0


def default_severity(w20_m_s: float) -> int:
    fps = w20_m_s * FPS_PER_M_S
    return 3 if fps <= 25.0 else (4 if fps <= 50.0 else 6)


def _numbers(term: str, parts: list[str], n_min: int, n_max: int) -> list[float]:
    if not n_min <= len(parts) <= n_max:
        raise WindSpecError(f"wind term {term!r}: expected {n_min}..{n_max} numbers, got {len(parts)}")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise WindSpecError(f"wind term {term!r}: not a number") from None
    if not all(math.isfinite(v) for v in vals):
        raise WindSpecError(f"wind term {term!r}: numbers must be finite")
    return vals


def parse_wind(text: str | WindSpec | None) -> WindSpec:
    """Parse a wind spec (see the module docstring). ``WindSpec`` instances pass through."""
    if isinstance(text, WindSpec):
        return text
    s = "".join((text or "").split()).lower()
    if s in ("", "none", "calm"):
        return WindSpec()
    kw: dict = {}
    for term in s.split("+"):
        kind, _, rest = term.partition(":")
        parts = rest.split(":") if rest else []
        if kind in kw or (kind == "turb" and "turb_w20_m_s" in kw):
            raise WindSpecError(f"wind term {kind!r} given twice in {text!r}")
        if kind == "steady":
            n, e, d = _numbers(term, parts, 3, 3)
            kw["steady_ned_m_s"] = (n, e, d)
        elif kind == "turb":
            v = _numbers(term, parts, 1, 3)
            if v[0] < 0.0:
                raise WindSpecError(f"wind term {term!r}: W20 must be >= 0")
            sev = int(v[1]) if len(v) > 1 else default_severity(v[0])
            typ = int(v[2]) if len(v) > 2 else 3
            if not 0 <= sev <= 7 or (len(v) > 1 and v[1] != int(v[1])):
                raise WindSpecError(f"wind term {term!r}: severity must be an integer 0..7")
            if typ not in (3, 4):
                raise WindSpecError(f"wind term {term!r}: type must be 3 (Milspec) or 4 (Tustin)")
            kw.update(turb_w20_m_s=v[0], turb_severity=sev, turb_type=typ)
        elif kind == "gust":
            v = _numbers(term, parts, 1, 3)
            if v[0] < 0.0 or (len(v) > 1 and v[1] <= 0.0) or (len(v) > 2 and v[2] <= 0.0):
                raise WindSpecError(f"wind term {term!r}: magnitude >= 0, period and duration > 0")
            kw["gust_m_s"] = v[0]
            if len(v) > 1:
                kw["gust_period_s"] = v[1]
            if len(v) > 2:
                kw["gust_duration_s"] = v[2]
        else:
            raise WindSpecError(f"unknown wind term {term!r} in {text!r} (steady:N:E:D, turb:W20, gust:MAG)")
        kw.setdefault(kind, True)
    kw = {k: v for k, v in kw.items() if k not in ("steady", "turb", "gust")}
    return WindSpec(**kw)
