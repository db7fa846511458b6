"""int16/uint16 MAVLink fields from floats: rounding half away from zero, clamped, NaN as 0."""

import math

import pytest

from mavio.fields import to_i16, to_u16


@pytest.mark.parametrize("x, want", [
    (0.0, 0), (0.4, 0), (0.5, 1), (1.5, 2), (2.5, 3), (-0.4, 0), (-0.5, -1), (-2.5, -3), (-1.49, -1),
    (32766.4, 32766), (32766.5, 32767), (40000.0, 32767), (-32767.4, -32767), (-32767.5, -32768),
    (-1e9, -32768), (math.inf, 32767), (-math.inf, -32768), (math.nan, 0),
])
def test_i16(x, want):
    assert to_i16(x) == want and type(to_i16(x)) is int


@pytest.mark.parametrize("x, want", [
    (0.0, 0), (0.5, 1), (2.5, 3), (-3.0, 0), (65534.4, 65534), (65534.5, 65535), (1e9, 65535),
    (math.inf, 65535), (math.nan, 0),
])
def test_u16(x, want):
    assert to_u16(x) == want
