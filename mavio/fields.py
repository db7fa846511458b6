"""Integer MAVLink fields from floats: one rounding, one clamp, for every sender (HIL and telemetry).

Velocities in cm/s, accelerations in mG, speeds, headings and accuracies go out as int16/uint16 fields
(HIL_GPS, HIL_STATE_QUATERNION, GLOBAL_POSITION_INT, …). Rounding is **half away from zero** (2.5 -> 3,
-2.5 -> -3, as C's ``lround``), then the value is clamped to the field's range; a NaN goes out as 0 (a
diverged simulation must not crash the plant) and ±inf as the range's end.
"""

from __future__ import annotations


def to_i16(x: float) -> int:
    """``x`` rounded half away from zero, clamped to int16 [-32768, 32767]; NaN -> 0."""
    if x >= 0.0:
        return int(x + 0.5) if x < 32766.5 else 32767
    if x < 0.0:
        return -int(0.5 - x) if x > -32767.5 else -32768
    return 0


def to_u16(x: float) -> int:
    """``x`` rounded half away from zero, clamped to uint16 [0, 65535]; NaN and negatives -> 0."""
    if x > 0.0:
        return int(x + 0.5) if x < 65534.5 else 65535
    return 0
