"""Plant-side geodesy, standard atmosphere and Earth magnetic field (the plant's own small
conversions: it never imports ``unicontrol_offboard``).

* Local NED <-> geodetic: tangent plane at the home point with the WGS-84 meridian and prime
  vertical radii of curvature (error < 1 mm over 1 km, far below GPS noise). JSBSim itself
  propagates on the full WGS-84 ellipsoid; this is only how the plant reports positions.
* ISA (ICAO standard atmosphere, troposphere): T = 288.15 - 0.0065 h K,
  p = 101325 (T/288.15)^5.25588 Pa. JSBSim's default atmosphere is the same standard (the tests
  compare the two).
* Magnetic field: a documented approximation. Near the default home (McGill, Montreal, within
  2 deg) the field is the fixed NED vector of ``MONTREAL_FIELD``: declination -14.0 deg
  (west), inclination 67.8 deg, total 0.535 gauss (E: rounded World Magnetic Model 2020 values for
  45.5 N, 73.6 W). Elsewhere a centred tilted dipole with the IGRF-13 epoch-2020 degree-1
  coefficients (g10 -29404.8, g11 -1450.9, h11 4652.5 nT) gives intensity and inclination within
  ~10-20 % / ~10 deg; its declination can be wrong by tens of degrees, so pass the mag_* knobs
  (plant/physics/params.py) for a precise field at another home.
"""

from __future__ import annotations

import math

WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)

ISA_T0_K = 288.15
ISA_P0_PA = 101325.0
ISA_LAPSE_K_M = 0.0065
ISA_EXP = 5.255877  # g0 M / (R L)

DEFAULT_HOME = (45.5048, -73.5772, 30.0)  # McGill University, Montreal (the paper's test area)


def earth_radii_m(lat_deg: float) -> tuple[float, float]:
    """Meridian (north) and prime-vertical (east) radii of curvature at ``lat_deg``."""
    s = math.sin(math.radians(lat_deg))
    w = math.sqrt(1.0 - WGS84_E2 * s * s)
    return WGS84_A * (1.0 - WGS84_E2) / (w * w * w), WGS84_A / w


class LocalFrame:
    """Tangent-plane NED frame at a home point; cheap per-call conversions."""

    __slots__ = ("lat0", "lon0", "alt0", "_m_per_deg_lat", "_m_per_deg_lon")

    def __init__(self, lat0_deg: float, lon0_deg: float, alt0_m: float) -> None:
        self.lat0, self.lon0, self.alt0 = float(lat0_deg), float(lon0_deg), float(alt0_m)
        rm, rn = earth_radii_m(lat0_deg)
        self._m_per_deg_lat = math.radians(1.0) * (rm + alt0_m)
        self._m_per_deg_lon = math.radians(1.0) * (rn + alt0_m) * math.cos(math.radians(lat0_deg))

    def ned_from_geodetic(self, lat_deg: float, lon_deg: float, alt_m: float) -> tuple[float, float, float]:
        return ((lat_deg - self.lat0) * self._m_per_deg_lat,
                (lon_deg - self.lon0) * self._m_per_deg_lon,
                self.alt0 - alt_m)

    def geodetic_from_ned(self, n_m: float, e_m: float, d_m: float) -> tuple[float, float, float]:
        return (self.lat0 + n_m / self._m_per_deg_lat,
                self.lon0 + e_m / self._m_per_deg_lon,
                self.alt0 - d_m)


def isa_temperature_k(alt_m: float) -> float:
    return ISA_T0_K - ISA_LAPSE_K_M * alt_m


def isa_pressure_pa(alt_m: float) -> float:
    return ISA_P0_PA * (isa_temperature_k(alt_m) / ISA_T0_K) ** ISA_EXP


def isa_density_kg_m3(alt_m: float) -> float:
    return isa_pressure_pa(alt_m) / (287.05287 * isa_temperature_k(alt_m))


def pressure_altitude_m(p_pa: float) -> float:
    """Inverse of :func:`isa_pressure_pa` (what a barometric altimeter reports)."""
    if not p_pa > 0.0:
        return float("nan")
    return (ISA_T0_K / ISA_LAPSE_K_M) * (1.0 - (p_pa / ISA_P0_PA) ** (1.0 / ISA_EXP))


def field_from_angles(decl_deg: float, incl_deg: float, total_gauss: float) -> tuple[float, float, float]:
    """NED field vector from declination (east of north), inclination (down) and intensity."""
    d, i = math.radians(decl_deg), math.radians(incl_deg)
    h = total_gauss * math.cos(i)
    return (h * math.cos(d), h * math.sin(d), total_gauss * math.sin(i))


MONTREAL_FIELD = field_from_angles(-14.0, 67.8, 0.535)

_G10, _G11, _H11 = -29404.8, -1450.9, 4652.5  # IGRF-13, 2020.0, nT


def dipole_field_ned_gauss(lat_deg: float, lon_deg: float) -> tuple[float, float, float]:
    """Centred tilted dipole (IGRF degree 1) at the Earth's surface, in gauss (1 G = 1e5 nT)."""
    th, ph = math.radians(90.0 - lat_deg), math.radians(lon_deg)
    gh = _G11 * math.cos(ph) + _H11 * math.sin(ph)
    b_r = 2.0 * (_G10 * math.cos(th) + gh * math.sin(th))
    b_t = _G10 * math.sin(th) - gh * math.cos(th)
    b_p = _G11 * math.sin(ph) - _H11 * math.cos(ph)
    return (-b_t * 1e-5, b_p * 1e-5, -b_r * 1e-5)


def earth_field_ned_gauss(lat_deg: float, lon_deg: float) -> tuple[float, float, float]:
    """The plant's magnetic field at a home point (see the module docstring)."""
    if abs(lat_deg - DEFAULT_HOME[0]) <= 2.0 and abs(lon_deg - DEFAULT_HOME[1]) <= 2.0:
        return MONTREAL_FIELD
    return dipole_field_ned_gauss(lat_deg, lon_deg)
