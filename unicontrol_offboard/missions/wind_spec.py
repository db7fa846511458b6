"""Checking a SIL wind spec (mission ``[sil] wind``, ``fly --wind``, ``sweep --wind``) before the plant starts.

The plant owns the wind — grammar, meaning, JSBSim (``plant/physics/wind.py``) — so the check is the plant's own
parser, called here: a typo becomes a usage error that names the mission file and key (or ``--wind``)
instead of a plant that exits at start-up. The dependency runs one way only, as the SIL launcher's
(``runner/sil.py``) does: the controller never uses the plant's model of the world, and the plant never
imports this package. ``plant.wind`` is pure Python (math, dataclasses): importing it loads no JSBSim.
"""

from __future__ import annotations

from plant.physics.wind import WindSpecError, parse_wind

__all__ = ["WindSpecError", "check_wind_spec"]


def check_wind_spec(text) -> str:
    """Return ``text`` unchanged if the plant accepts it as a wind spec, else raise :class:`WindSpecError`."""
    if not isinstance(text, str):
        raise WindSpecError(f"expected a string, got {type(text).__name__}")
    parse_wind(text)
    return text
