"""Wind for the plant: steady wind, JSBSim's own Dryden turbulence and discrete 1-cosine gusts, driven from
a :class:`WindSpec` (the grammar of a wind spec, and its parser, are ``simspec/wind.py``: shared with the
offboard process, which checks a mission's wind before it starts the plant).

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

from simspec.wind import FPS_PER_M_S, WindSpec, WindSpecError, default_severity, parse_wind

__all__ = ["FPS_PER_M_S", "WindDriver", "WindSpec", "WindSpecError", "default_severity", "parse_wind"]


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
