"""unicontrol offboard process: the unified controller of Bulka & Nahon, its control allocation,
the MAVLink link and the mission runner."""

__version__ = "0.1.0"
