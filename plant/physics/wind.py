"""Wind for the plant: steady wind, JSBSim's own Dryden turbulence and discrete 1-cosine gusts.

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

JSBSim facts (AIRFRAME-FACTS sec. 5 [W]): turbulence needs both
``atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps`` and ``.../severity`` (severity 0 =
off); below 1000 ft the scale lengths use h = altitude above SEA LEVEL (L_w = h), not above
ground, so with home at 30 m MSL the turbulence is a little longer-scaled than a ground-referenced
model would make it. JSBSim's Dryden filters are driven by the vehicle's airspeed (frozen
turbulence, time constants L/V; zero output at V = 0): a vehicle hovering in still air sees
almost no turbulence, so give a hovering vehicle the mean wind that goes with W20 as well
(e.g. ``steady:0:4:0+turb:6``). The turbulence and gust random numbers come from the generator seeded by
``atmosphere/randomseed`` (set from the plant seed), so a run is reproducible.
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


class WindDriver:
    """Applies a :class:`WindSpec` to a JSBSim FGFDMExec and schedules the discrete gusts.

    ``next_gust_step`` is the physics step at which :meth:`fire_gust` must be called (the
    plant compares one integer per step; no per-step cost otherwise)."""

    NEVER = 1 << 62

    def __init__(self, spec: WindSpec, rng, physics_hz: float) -> None:
        self.spec = spec
        self._rng = rng
        self._hz = physics_hz
        self.gusts_fired = 0
        self.next_gust_step = self.NEVER
        if spec.gust_m_s > 0.0:
            self.next_gust_step = self._draw_interval_steps(0)

    def _draw_interval_steps(self, now_step: int) -> int:
        wait_s = max(self.spec.gust_duration_s, float(self._rng.exponential(self.spec.gust_period_s)))
        return now_step + max(1, int(round(wait_s * self._hz)))

    def configure(self, fdm, jsbsim_seed: int) -> None:
        """Seed JSBSim's wind generator and set the turbulence parameters (before run_ic).

        JSBSim's run_ic re-initialises the steady wind from the initial conditions and its
        Tustin filter (turb-type 4) turns the whole state into NaN when run_ic (dt = 0) runs
        while it is on, so the wind itself is switched on by :meth:`activate` after the last
        run_ic (the plant calls it again after each run_ic of its own)."""
        sp = self.spec
        fdm["atmosphere/randomseed"] = int(jsbsim_seed)
        fdm["atmosphere/turb-type"] = 0
        if sp.has_turbulence:
            fdm["atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"] = sp.turb_w20_m_s * FPS_PER_M_S
            fdm["atmosphere/turbulence/milspec/severity"] = sp.turb_severity

    def activate(self, fdm, on: bool = True) -> None:
        """Steady wind and turbulence on (after the last run_ic) or turbulence off (before one)."""
        n, e, d = self.spec.steady_ned_m_s
        fdm["atmosphere/wind-north-fps"] = n * FPS_PER_M_S
        fdm["atmosphere/wind-east-fps"] = e * FPS_PER_M_S
        fdm["atmosphere/wind-down-fps"] = d * FPS_PER_M_S
        fdm["atmosphere/turb-type"] = self.spec.turb_type if (on and self.spec.has_turbulence) else 0

    def fire_gust(self, fdm, now_step: int) -> None:
        """Start one 1-cosine gust (JSBSim cosine-gust, local NED frame) and schedule the next."""
        sp = self.spec
        az = float(self._rng.uniform(0.0, 2.0 * math.pi))
        third = sp.gust_duration_s / 3.0
        fdm["atmosphere/cosine-gust/startup-duration-sec"] = third
        fdm["atmosphere/cosine-gust/steady-duration-sec"] = third
        fdm["atmosphere/cosine-gust/end-duration-sec"] = third
        fdm["atmosphere/cosine-gust/magnitude-ft_sec"] = sp.gust_m_s * FPS_PER_M_S
        fdm["atmosphere/cosine-gust/frame"] = 3
        fdm["atmosphere/cosine-gust/X-velocity-ft_sec"] = math.cos(az)
        fdm["atmosphere/cosine-gust/Y-velocity-ft_sec"] = math.sin(az)
        fdm["atmosphere/cosine-gust/Z-velocity-ft_sec"] = 0.0
        fdm["atmosphere/cosine-gust/start"] = 1
        self.gusts_fired += 1
        self.next_gust_step = self._draw_interval_steps(now_step)
