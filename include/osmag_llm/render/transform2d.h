// The map -> osmag transform of the project (README "Frames"): p_osmag = scale * R(yaw) * p_map + (x, y).
// Same convention and names as src/osmag_llm/align.py (Transform2D) and the `map_to_osmag: {x, y, yaw, scale}`
// parameter of the nodes.  Header only.
#ifndef OSMAG_LLM_RENDER_TRANSFORM2D_H
#define OSMAG_LLM_RENDER_TRANSFORM2D_H

#include <cmath>

#include "osmag_llm/map/geometry.h"

namespace osmag
{

/// A 2D similarity: p -> scale * R(yaw) * p + (x, y).  As map_to_osmag it maps `map` coordinates to `osmag` ones.
struct Transform2D
{
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;    ///< rad, counter-clockwise
  double scale = 1.0;  ///< > 0

  Transform2D() = default;
  Transform2D(double x_, double y_, double yaw_, double scale_ = 1.0) : x(x_), y(y_), yaw(yaw_), scale(scale_) {}

  Point apply(const Point& p) const
  {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return Point(scale * (c * p.x - s * p.y) + x, scale * (s * p.x + c * p.y) + y);
  }

  /// The transform q -> p with apply(p) == q (osmag_to_map from map_to_osmag).
  Transform2D inverse() const
  {
    const double c = std::cos(-yaw), s = std::sin(-yaw);
    const double k = 1.0 / scale;
    return Transform2D(-k * (c * x - s * y), -k * (s * x + c * y), -yaw, k);
  }

  /// this after other: p -> this->apply(other.apply(p)).
  Transform2D compose(const Transform2D& other) const
  {
    const Point t = apply(Point(other.x, other.y));
    return Transform2D(t.x, t.y, yaw + other.yaw, scale * other.scale);
  }

  bool isIdentity(double eps = 1e-12) const
  {
    return std::fabs(x) <= eps && std::fabs(y) <= eps && std::fabs(yaw) <= eps && std::fabs(scale - 1.0) <= eps;
  }
};

}  // namespace osmag

#endif  // OSMAG_LLM_RENDER_TRANSFORM2D_H
