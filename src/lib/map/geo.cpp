#include "osmag_llm/map/geo.h"

#include <algorithm>
#include <cmath>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

namespace osmag
{

GeoFrame::GeoFrame() : GeoFrame(0.0, 0.0) {}

GeoFrame::GeoFrame(double lat0, double lon0)
  : lat0_(lat0),
    lon0_(lon0),
    lc_(new GeographicLib::LocalCartesian(lat0, lon0, 0.0, GeographicLib::Geocentric::WGS84()))
{
}

GeoFrame::GeoFrame(const GeoFrame& o) : GeoFrame(o.lat0_, o.lon0_) {}

GeoFrame& GeoFrame::operator=(const GeoFrame& o)
{
  if (this != &o)
  {
    lat0_ = o.lat0_;
    lon0_ = o.lon0_;
    lc_.reset(new GeographicLib::LocalCartesian(lat0_, lon0_, 0.0, GeographicLib::Geocentric::WGS84()));
  }
  return *this;
}

GeoFrame::~GeoFrame() = default;

Point GeoFrame::forward(double lat, double lon) const
{
  double x, y, z;
  lc_->Forward(lat, lon, 0.0, x, y, z);
  return Point(x, y);
}

void GeoFrame::inverse(const Point& p, double* lat_out, double* lon_out) const
{
  // The ENU point (x, y, u) that lies on the ellipsoid: iterate on u, then refine the horizontal residual.
  double u = 0.0, lat = lat0_, lon = lon0_, h = 0.0;
  for (int i = 0; i < 8; ++i)
  {
    lc_->Reverse(p.x, p.y, u, lat, lon, h);
    if (std::abs(h) < 1e-9)
      break;
    u -= h;
  }
  const double a = 6378137.0;  // WGS84 equatorial radius
  const double deg = 57.295779513082320876798;  // 180 / pi
  for (int i = 0; i < 3; ++i)
  {
    const Point f = forward(lat, lon);
    const double ex = p.x - f.x, ey = p.y - f.y;
    if (std::abs(ex) < 1e-9 && std::abs(ey) < 1e-9)
      break;
    lat += ey / a * deg;
    lon += ex / (a * std::max(std::cos(lat / deg), 1e-9)) * deg;
  }
  *lat_out = lat;
  *lon_out = lon;
}

}  // namespace osmag
