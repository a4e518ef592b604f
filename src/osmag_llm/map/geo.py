"""WGS84 geodetic <-> local tangent plane (ENU) conversion: the ``osmag`` metric frame.

Matches GeographicLib's ``LocalCartesian`` (used by the C++ model) with every height taken as 0: a point is mapped
to ECEF on the ellipsoid and rotated into east/north/up at the origin; the up component is dropped.
"""
import math
from typing import List, Tuple

from . import native

WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)


def geodetic_to_ecef(lat_deg: float, lon_deg: float, h: float = 0.0) -> Tuple[float, float, float]:
    phi = math.radians(lat_deg)
    lam = math.radians(lon_deg)
    sphi, cphi = math.sin(phi), math.cos(phi)
    n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * sphi * sphi)
    return ((n + h) * cphi * math.cos(lam), (n + h) * cphi * math.sin(lam), (n * (1.0 - WGS84_E2) + h) * sphi)


def ecef_to_geodetic(x: float, y: float, z: float) -> Tuple[float, float, float]:
    """Iterative inverse (converges to < 1e-12 rad in a few steps near the surface)."""
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    lat = math.atan2(z, p * (1.0 - WGS84_E2))
    h = 0.0
    for _ in range(10):
        s = math.sin(lat)
        n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * s * s)
        h = p / math.cos(lat) - n if abs(math.cos(lat)) > 1e-12 else abs(z) - n * (1.0 - WGS84_E2)
        lat = math.atan2(z, p * (1.0 - WGS84_E2 * n / (n + h)))
    return math.degrees(lat), math.degrees(lon), h


class LocalTangentPlane:
    """ENU plane at an origin (lat0, lon0) on the WGS84 ellipsoid; x east, y north, metres."""

    def __init__(self, lat0: float, lon0: float):
        self.lat0 = lat0
        self.lon0 = lon0
        self._origin = geodetic_to_ecef(lat0, lon0)
        phi, lam = math.radians(lat0), math.radians(lon0)
        self._sphi, self._cphi = math.sin(phi), math.cos(phi)
        self._slam, self._clam = math.sin(lam), math.cos(lam)

    def forward(self, lat: float, lon: float) -> Tuple[float, float]:
        return self.forward_many([(lat, lon)])[0]

    def forward_many(self, lat_lon: List[Tuple[float, float]]) -> List[Tuple[float, float]]:
        """(east, north) of each (lat, lon): :func:`geodetic_to_ecef` at height 0, inlined for a map's nodes (one
        loop, no call per point), minus the origin, rotated into the origin's east / north."""
        sin, cos, sqrt, rad = math.sin, math.cos, math.sqrt, math.radians
        ox, oy, oz = self._origin
        sl, cl, sp, cp = self._slam, self._clam, self._sphi, self._cphi
        a, e2 = WGS84_A, WGS84_E2
        if type(lat_lon) is list and len(lat_lon) > native.MIN_BATCH:   # bit for bit the same
            got = native.enu_many(lat_lon, (ox, oy, oz, sl, cl, sp, cp, a, e2))
            if got is not None:
                return got
        out = []
        for lat, lon in lat_lon:
            phi, lam = rad(lat), rad(lon)
            sphi, cphi = sin(phi), cos(phi)
            n = a / sqrt(1.0 - e2 * sphi * sphi)
            dx = n * cphi * cos(lam) - ox
            dy = n * cphi * sin(lam) - oy
            dz = n * (1.0 - e2) * sphi - oz
            out.append((-sl * dx + cl * dy, -sp * cl * dx - sp * sl * dy + cp * dz))
        return out

    def inverse(self, x: float, y: float) -> Tuple[float, float]:
        """(x, y) in metres -> (lat, lon) of the point on the ellipsoid whose forward() is (x, y) (< 0.1 mm)."""
        u = 0.0
        lat, lon = self.lat0, self.lon0
        for _ in range(8):
            dx = -self._slam * x - self._sphi * self._clam * y + self._cphi * self._clam * u
            dy = self._clam * x - self._sphi * self._slam * y + self._cphi * self._slam * u
            dz = self._cphi * y + self._sphi * u
            lat, lon, h = ecef_to_geodetic(self._origin[0] + dx, self._origin[1] + dy, self._origin[2] + dz)
            if abs(h) < 1e-9:
                break
            u -= h
        # Refine the horizontal residual (the up-correction moves the point slightly).
        for _ in range(3):
            fx, fy = self.forward(lat, lon)
            ex, ey = x - fx, y - fy
            if abs(ex) < 1e-9 and abs(ey) < 1e-9:
                break
            lat += math.degrees(ey / WGS84_A)
            lon += math.degrees(ex / (WGS84_A * max(math.cos(math.radians(lat)), 1e-9)))
        return lat, lon
