"""Checking a SIL wind spec (mission ``[sil] wind``, ``fly --wind``, ``sweep --wind``) before the plant starts.

The grammar is the plant's option grammar, ``simspec/wind.py``, which the plant parses with too: a typo becomes
a usage error that names the mission file and key (or ``--wind``) instead of a plant that exits at start-up.
The offboard process starts the plant but never imports it (tests/test_offboard_imports_no_plant.py).
"""

from __future__ import annotations

from simspec.wind import WindSpecError, parse_wind

__all__ = ["WindSpecError", "check_wind_spec"]


def check_wind_spec(text) -> str:
    """Return ``text`` unchanged if the plant accepts it as a wind spec, else raise :class:`WindSpecError`."""
    if not isinstance(text, str):
        raise WindSpecError(f"expected a string, got {type(text).__name__}")
    parse_wind(text)
    return text
