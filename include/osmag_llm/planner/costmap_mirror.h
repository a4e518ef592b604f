// Keeps a CostGrid in step with a costmap_2d char map without rebuilding it per plan (ROS-free).
//
// sync() compares the costmap with the copy taken at the last sync, tile by tile (64 x 64 cells, row segments by
// memcmp), and re-reads only the tiles that changed into the CostGrid (CostGrid::updateFromCostmap); a new size,
// resolution or origin (or the first call) resets everything. The changed tiles are returned so the caller can drop
// what it cached about them (HierarchicalPlanner::invalidate).
#ifndef OSMAG_LLM_PLANNER_COSTMAP_MIRROR_H
#define OSMAG_LLM_PLANNER_COSTMAP_MIRROR_H

#include <vector>

#include "osmag_llm/planner/cost_grid.h"

namespace osmag
{
namespace nav
{

class CostmapMirror
{
public:
  static constexpr int kTile = 64;

  struct Update
  {
    bool reset = false;               ///< the grid was rebuilt (geometry changed, or first sync)
    std::vector<CellWindow> changed;  ///< tiles re-read (empty after a reset: everything is new)
    double ms = 0.0;
  };

  CostmapMirror(double cost_scale = 3.0, bool allow_unknown = false, double unknown_penalty = 1.0)
    : cost_scale_(cost_scale), allow_unknown_(allow_unknown), unknown_penalty_(unknown_penalty)
  {
  }
  /// `costs`: geometry.size() bytes, row-major, costmap_2d order and values.
  Update sync(const GridGeometry& geometry, const unsigned char* costs, CostGrid* grid);

private:
  double cost_scale_;
  bool allow_unknown_;
  double unknown_penalty_;
  GridGeometry geometry_;
  std::vector<unsigned char> copy_;
  bool have_ = false;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_COSTMAP_MIRROR_H
