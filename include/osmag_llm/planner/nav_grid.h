// The occupancy grid the planners work on (ROS-free).
//
// Cell convention (shared with the rasterizer and nav_msgs/OccupancyGrid): cell (x, y) covers
// [origin_x + x*res, origin_x + (x+1)*res) x [origin_y + y*res, origin_y + (y+1)*res) in the grid frame (the `osmag`
// frame), i.e. the origin is the lower-left *corner* of cell (0, 0), cells are addressed by their centres
// (origin + (i + 0.5) * res), rows are stored bottom-up (row 0 = lowest y, y up), index = y * width + x.
// Values as nav_msgs/OccupancyGrid: -1 unknown, 0 free, 100 occupied (anything >= the lethal threshold is occupied).
#ifndef OSMAG_LLM_PLANNER_NAV_GRID_H
#define OSMAG_LLM_PLANNER_NAV_GRID_H

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace osmag
{
namespace nav
{

constexpr int8_t kUnknownCell = -1;
constexpr int8_t kFreeCell = 0;
constexpr int8_t kOccupiedCell = 100;

struct Vec2
{
  double x = 0.0;
  double y = 0.0;
  Vec2() = default;
  Vec2(double x_, double y_) : x(x_), y(y_) {}
  Vec2 operator+(const Vec2& o) const { return Vec2(x + o.x, y + o.y); }
  Vec2 operator-(const Vec2& o) const { return Vec2(x - o.x, y - o.y); }
  Vec2 operator*(double s) const { return Vec2(x * s, y * s); }
  double norm() const { return std::hypot(x, y); }
};

inline double distance(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

struct Cell
{
  int x = 0;
  int y = 0;
  Cell() = default;
  Cell(int x_, int y_) : x(x_), y(y_) {}
  bool operator==(const Cell& o) const { return x == o.x && y == o.y; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};

/// Size, resolution and placement of a grid.
struct GridGeometry
{
  int width = 0;
  int height = 0;
  double resolution = 0.05;  ///< metres per cell
  double origin_x = 0.0;     ///< lower-left corner of cell (0, 0) in the grid frame
  double origin_y = 0.0;

  size_t size() const { return static_cast<size_t>(width) * static_cast<size_t>(height); }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  bool contains(const Cell& c) const { return contains(c.x, c.y); }
  int index(int x, int y) const { return y * width + x; }
  int index(const Cell& c) const { return c.y * width + c.x; }
  Cell cellOf(int index) const { return Cell(index % width, index / width); }
  /// The cell containing (wx, wy) (may be outside the grid: check contains()).
  Cell worldToCell(const Vec2& p) const
  {
    return Cell(static_cast<int>(std::floor((p.x - origin_x) / resolution)),
                static_cast<int>(std::floor((p.y - origin_y) / resolution)));
  }
  Vec2 cellCentre(const Cell& c) const
  {
    return Vec2(origin_x + (c.x + 0.5) * resolution, origin_y + (c.y + 0.5) * resolution);
  }
  Vec2 cellCentre(int index) const { return cellCentre(cellOf(index)); }
  bool sameAs(const GridGeometry& o) const
  {
    return width == o.width && height == o.height && resolution == o.resolution && origin_x == o.origin_x &&
           origin_y == o.origin_y;
  }
};

/// An occupancy grid (values as nav_msgs/OccupancyGrid) and its geometry.
struct NavGrid
{
  GridGeometry geometry;
  std::vector<int8_t> data;  ///< size() == geometry.size()
  std::string frame_id = "osmag";

  NavGrid() = default;
  NavGrid(int width, int height, double resolution, double origin_x = 0.0, double origin_y = 0.0,
          int8_t fill = kFreeCell)
  {
    geometry.width = width;
    geometry.height = height;
    geometry.resolution = resolution;
    geometry.origin_x = origin_x;
    geometry.origin_y = origin_y;
    data.assign(geometry.size(), fill);
  }
  int8_t at(int x, int y) const { return data[static_cast<size_t>(geometry.index(x, y))]; }
  int8_t& at(int x, int y) { return data[static_cast<size_t>(geometry.index(x, y))]; }
  /// Sets every cell whose centre lies in the axis-aligned box [x0, x1] x [y0, y1] (metres) to `value`.
  void fillBox(double x0, double y0, double x1, double y1, int8_t value);
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_NAV_GRID_H
