"""Missions: the mission file loader (``loader.py``), the reference generators of its segments (``segments.py``,
``capture.py``), the flight metrics its criteria read (``metrics.py``) and the check of its SIL wind spec."""
