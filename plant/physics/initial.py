"""The plant's initial condition: the ``initial`` string of :class:`plant.physics.model.PlantConfig` and the JSBSim
initial-condition properties it sets.

``ground``: level on the contacts (the model's ``params/ground-pitch-deg``), the lowest contact 0.5 mm above the
terrain at home, then settled by the plant. ``air:ALT_M[:SPEED_M_S]``: ALT above home, flying north at SPEED; the
fixed-wing in its level trim (:func:`plant.physics.trim.initial_trim`), or hanging nose-up on its propeller when
no trim exists at that speed (below ``MIN_TRIM_SPEED_M_S``)."""

from __future__ import annotations

import math

from plant.physics.params import PlantConfigError

FT = 0.3048


def parse_initial(text: str) -> tuple[str, float, float]:
    """``ground`` or ``air:ALT_M[:SPEED_M_S]`` -> (kind, alt_m, speed_m_s)."""
    parts = (text or "ground").strip().lower().split(":")
    if parts == ["ground"]:
        return "ground", 0.0, 0.0
    try:
        if parts[0] == "air" and len(parts) in (2, 3):
            alt, speed = float(parts[1]), float(parts[2]) if len(parts) == 3 else 0.0
            if alt > 0.0 and speed >= 0.0 and math.isfinite(alt + speed):
                return "air", alt, speed
    except ValueError:
        pass
    raise PlantConfigError(f"initial {text!r}: expected 'ground' or 'air:ALT_M:SPEED_M_S' (ALT > 0)")


def set_home(fdm, lat_deg: float, lon_deg: float, alt_m: float) -> None:
    """At home (terrain at the home altitude), wings level, heading north, at rest."""
    fdm["ic/lat-geod-deg"] = lat_deg
    fdm["ic/long-gc-deg"] = lon_deg
    fdm["ic/terrain-elevation-ft"] = alt_m / FT
    for p in ("ic/phi-rad", "ic/psi-true-rad", "ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec",
              "ic/u-fps", "ic/v-fps", "ic/w-fps"):
        fdm[p] = 0.0


def set_on_ground(fdm, info) -> None:
    """At the ground pitch, the lowest contact (body FRD, ``info.contacts_body_m``) 0.5 mm above the terrain."""
    th = math.radians(info.defaults.get("params/ground-pitch-deg", 0.0))
    depth = max(-x * math.sin(th) + z * math.cos(th) for x, _y, z in info.contacts_body_m)
    fdm["ic/theta-rad"] = th
    fdm["ic/h-agl-ft"] = (depth + 0.0005) / FT


def set_flight(fdm, speed_m_s: float, trim, hanging: bool) -> None:
    """Flying north at ``speed_m_s``: at the trim's angle of attack and sideslip (pitch = alpha, level flight path),
    level without a trim, or at rest nose-up (``hanging``)."""
    th, a, b, v = 0.0, 0.0, 0.0, speed_m_s
    if trim is not None:
        th = a = trim.alpha_rad
        b = trim.beta_rad
    elif hanging:
        th, v = math.pi / 2 - 1e-6, 0.0
    fdm["ic/theta-rad"] = th
    fdm["ic/u-fps"] = v * math.cos(a) * math.cos(b) / FT
    fdm["ic/v-fps"] = v * math.sin(b) / FT
    fdm["ic/w-fps"] = v * math.sin(a) * math.cos(b) / FT
