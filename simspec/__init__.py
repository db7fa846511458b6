"""The SIL plant's option grammar, shared by the offboard process, which checks a mission before it starts the
plant, and the plant, which parses it.

Pure parsing (no JSBSim, no numpy): the offboard process imports this package, never ``plant``; the plant imports
it, never ``unicontrol_offboard``. What a parsed option does to the simulation stays in the plant
(e.g. ``plant/physics/wind.py`` drives JSBSim's wind from a :class:`WindSpec`).
"""

from .wind import WindSpec, WindSpecError, parse_wind

__all__ = ["WindSpec", "WindSpecError", "parse_wind"]
