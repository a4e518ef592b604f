// Obstacles seen by depth cameras and lasers, for the planners (ROS-free; OctoMap).
//
// Each scan (points in the grid frame, z up from the floor, and the sensor origin) is integrated into an
// octomap::OcTree: a point in the height band [min_height, max_height] within obstacle_range of the sensor marks its
// voxel (a hit); every ray clears the voxels it crosses (misses) up to the point or raytrace_range, whichever is
// nearer -- also the rays of points outside the band (floor, ceiling) and of points beyond obstacle_range, so an
// obstacle that went away is cleared by what is seen through or behind it. Laser "no return" beams (range_max) can be
// passed as clear-only rays. A voxel is occupied by OctoMap's log-odds rule (prob_hit, prob_miss, clamping).
// project() gives the occupied voxels in the band, projected on a 2D grid, as lethal cells: a cell is lethal when an
// occupied band voxel's xy square covers the cell's centre.
#ifndef OSMAG_LLM_PLANNER_OBSTACLE_OVERLAY_H
#define OSMAG_LLM_PLANNER_OBSTACLE_OVERLAY_H

#include <memory>
#include <vector>

#include "osmag_llm/planner/cost_grid.h"

namespace octomap
{
class OcTree;
}

namespace osmag
{
namespace nav
{

struct Point3
{
  double x = 0.0, y = 0.0, z = 0.0;
  Point3() = default;
  Point3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
};

struct OverlayParams
{
  double resolution = 0.05;      ///< voxel size, m (use the grid's resolution so voxels line up with cells)
  double min_height = 0.05;      ///< m above the floor: lower points (the floor) do not mark
  double max_height = 1.8;       ///< m: higher points (ceiling, above the robot) do not mark
  double obstacle_range = 3.5;   ///< m from the sensor: farther points do not mark
  double raytrace_range = 4.0;   ///< m: rays clear up to this distance
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.12;
  double clamp_max = 0.97;
  double occupancy_threshold = 0.5;
};

/// A box in the grid frame (m); empty until a point is added.
struct Box2
{
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  bool empty() const { return min_x > max_x; }
  void add(double x, double y)
  {
    min_x = x < min_x ? x : min_x;
    min_y = y < min_y ? y : min_y;
    max_x = x > max_x ? x : max_x;
    max_y = y > max_y ? y : max_y;
  }
  void add(const Box2& b)
  {
    if (!b.empty())
    {
      add(b.min_x, b.min_y);
      add(b.max_x, b.max_y);
    }
  }
  /// The cells of `g` this box touches, grown by `grow` cells (not clipped).
  CellWindow cells(const GridGeometry& g, int grow = 1) const;
};

class ObstacleOverlay
{
public:
  explicit ObstacleOverlay(const OverlayParams& params = OverlayParams());
  ~ObstacleOverlay();
  ObstacleOverlay(const ObstacleOverlay&) = delete;
  ObstacleOverlay& operator=(const ObstacleOverlay&) = delete;

  const OverlayParams& params() const { return params_; }
  /// New parameters; a new resolution drops everything integrated so far.
  void setParams(const OverlayParams& params);

  /// Integrates one scan. `points` mark (subject to band and range) and clear; `clear_only` endpoints only clear.
  /// Returns the xy box of every voxel updated (what project() must look at again).
  Box2 insertScan(const Point3& origin, const std::vector<Point3>& points,
                  const std::vector<Point3>& clear_only = std::vector<Point3>());

  /// The band's occupied voxels projected on `g` over the cells of `window` (clipped to the grid): patch[] is
  /// window-sized (row-major, bottom row first), 1 = lethal. Suits CostGrid::setOverlay(window, patch).
  void project(const GridGeometry& g, const CellWindow& window, std::vector<uint8_t>* patch) const;
  /// The xy box of every occupied band voxel (empty when none).
  Box2 occupiedBox() const;
  /// Occupied voxels in the band.
  size_t occupiedCount() const;
  /// Forgets everything.
  void clear();
  const octomap::OcTree& tree() const { return *tree_; }

private:
  OverlayParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_OBSTACLE_OVERLAY_H
