"""Metres -> WGS84 lat/lon for the generator, and the number formats of its output.

The forward map (geodetic -> ENU tangent plane at the root, heights 0) is the map model's own
(``osmag_llm.map.geo.LocalTangentPlane``, which matches GeographicLib's ``LocalCartesian`` used by the C++ model).
The generator needs the inverse to ~1e-8 m so that what it writes reads back to the layout's millimetres: a Newton
iteration on that exact forward map with the ellipsoid's radii of curvature as the Jacobian.
"""
import math
from typing import Tuple

from osmag_llm.map.geo import WGS84_A, WGS84_E2, LocalTangentPlane


class Enu(object):
    """ENU frame at (lat0, lon0, h=0).  forward() is the map model's; inverse() is its Newton inverse."""

    def __init__(self, lat0, lon0):
        # type: (float, float) -> None
        self.lat0, self.lon0 = lat0, lon0
        self.plane = LocalTangentPlane(lat0, lon0)

    def forward(self, lat, lon):
        # type: (float, float) -> Tuple[float, float]
        return self.plane.forward(lat, lon)

    @staticmethod
    def radii(lat_deg):
        # type: (float) -> Tuple[float, float]
        """Meridian (M) and prime-vertical (N) radii of curvature."""
        s = math.sin(math.radians(lat_deg))
        w = 1.0 - WGS84_E2 * s * s
        return WGS84_A * (1.0 - WGS84_E2) / (w * math.sqrt(w)), WGS84_A / math.sqrt(w)

    def inverse(self, x, y):
        # type: (float, float) -> Tuple[float, float]
        """(east, north) metres -> (lat, lon) on the ellipsoid whose forward() east/north equal (x, y)."""
        lat, lon = self.lat0, self.lon0
        for _ in range(30):
            e, n = self.forward(lat, lon)
            rx, ry = x - e, y - n
            if abs(rx) < 1e-8 and abs(ry) < 1e-8:  # 10 nm: ECEF doubles resolve ~1 nm at Earth radius
                return lat, lon
            m, nn = self.radii(lat)
            lat += math.degrees(ry / m)
            lon += math.degrees(rx / (nn * math.cos(math.radians(lat))))
        raise AssertionError("ENU inverse did not converge at (%.3f, %.3f)" % (x, y))


def fmt_deg(v):
    # type: (float) -> str
    """JOSM writes 11 decimals with trailing zeros dropped."""
    s = "%.11f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def fmt_num(v, nd=3):
    # type: (float, int) -> str
    s = ("%." + str(nd) + "f") % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s
