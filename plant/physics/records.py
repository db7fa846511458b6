"""The plant's records: :class:`PlantConfig`, what a :class:`plant.physics.model.Plant` is built from, and
:class:`Truth`, the true state it reports (SI; NED from home, body FRD, ``q_nb`` body relative to NED).

PlantConfig: ``airframe`` quadrotor | agile_fixed_wing; ``physics_hz`` (50..20000, JSBSim dt);
``seed`` (one numpy SeedSequence -> sensors, gusts, JSBSim's turbulence seed); ``sets`` mismatch
and sensor knobs (plant/physics/params.py); ``wind`` spec (plant/physics/wind.py); ``initial`` "ground" (settled
on the contacts for 0.6 s before t = 0) or "air:ALT_M:SPEED_M_S" (ALT above home, flying north;
the fixed-wing starts in its level trim at SPEED, or hanging nose-up on its propeller when SPEED
< 3 m/s; ``plant.trim`` holds the trim: plant/physics/initial.py); home point; ``sensor_noise``; ``model_root``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

from plant import geo


@dataclass(frozen=True)
class PlantConfig:
    airframe: str = "quadrotor"
    physics_hz: float = 1000.0
    seed: int = 0
    sets: Mapping[str, float] = field(default_factory=dict)
    wind: str = "none"
    initial: str = "ground"          # "ground" | "air:ALT_M[:SPEED_M_S]" (ALT above home)
    home_lat_deg: float = geo.DEFAULT_HOME[0]
    home_lon_deg: float = geo.DEFAULT_HOME[1]
    home_alt_m: float = geo.DEFAULT_HOME[2]
    sensor_noise: bool = True
    model_root: str | None = None     # JSBSim root dir; default airframes/jsbsim


@dataclass(frozen=True, slots=True)
class Truth:
    time_us: int
    pos_ned_m: tuple[float, float, float]
    vel_ned_m_s: tuple[float, float, float]
    q_nb: tuple[float, float, float, float]
    omega_b_rad_s: tuple[float, float, float]
    accel_b_m_s2: tuple[float, float, float]
    lat_deg: float
    lon_deg: float
    alt_msl_m: float
    airspeed_m_s: float
    on_ground: bool
