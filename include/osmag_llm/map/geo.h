// WGS84 geodetic <-> the `osmag` metric frame: the east/north plane of GeographicLib's LocalCartesian at the
// origin, every height taken as 0 (forward drops the up component).  Same convention as src/osmag_llm/map/geo.py.
#ifndef OSMAG_LLM_MAP_GEO_H
#define OSMAG_LLM_MAP_GEO_H

#include <memory>

#include "osmag_llm/map/geometry.h"

namespace GeographicLib
{
class LocalCartesian;
}

namespace osmag
{

class GeoFrame
{
public:
  GeoFrame();  ///< origin (0, 0)
  GeoFrame(double lat0, double lon0);
  GeoFrame(const GeoFrame& other);
  GeoFrame& operator=(const GeoFrame& other);
  ~GeoFrame();

  double originLat() const { return lat0_; }
  double originLon() const { return lon0_; }
  /// (lat, lon) in degrees -> (x east, y north) in metres.
  Point forward(double lat, double lon) const;
  /// (x, y) -> (lat, lon) of the point on the ellipsoid whose forward() is (x, y) (< 0.1 mm).
  void inverse(const Point& p, double* lat, double* lon) const;

private:
  double lat0_;
  double lon0_;
  std::unique_ptr<GeographicLib::LocalCartesian> lc_;
};

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_GEO_H
