// Per-area door costs and door distance fields for the hierarchical planner (ROS-free), computed lazily.
//
// For an area A of one level, on a coarse grid (the planning grid's cells merged k x k, k = round(coarse_resolution /
// resolution), at least 1): a coarse cell belongs to A when one of its fine cells is labelled A (or lies on one of
// A's doors) and is traversable; its step factor is the least factor of those fine cells (so coarse costs are
// about, and mostly under, the fine ones). From every door of A a Dijkstra over A's coarse cells gives a field: the
// cost from any cell of A to that door. The door-to-door cost matrix of A is read off the fields (the least value of a
// field on the other door's cells; doors A does not connect inside are infinitely far apart).
//
// Nothing is computed up front: an area is computed the first time the planner asks for it and kept until
// invalidate() drops it (a window of cells changed), so set-up is only the area labels and a far plan computes the
// areas its coarse search enters.
#ifndef OSMAG_LLM_PLANNER_DOOR_FIELDS_H
#define OSMAG_LLM_PLANNER_DOOR_FIELDS_H

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "osmag_llm/planner/cost_grid.h"
#include "osmag_llm/planner/route_graph.h"

namespace osmag
{
namespace nav
{

class DoorFields
{
public:
  struct Area
  {
    CellWindow window;           ///< coarse cells (inclusive) covering the area
    CellWindow fine;             ///< fine cells the area's computation read
    std::vector<int32_t> local;  ///< per window cell: index into the area's cells, -1 = not the area's
    std::vector<int32_t> win;    ///< per area cell: its window cell
    std::vector<float> factor;   ///< per area cell: step factor
    std::vector<int> doors;      ///< doors of the area on the level (RouteGraph indices)
    std::vector<float> fields;   ///< doors.size() x cells: cost to reach the door (inf = not connected)
    std::vector<double> cost;    ///< doors.size()^2: door-to-door costs inside the area
    std::vector<std::vector<int>> seeds;  ///< per door: its area cells (on the door segment)
    size_t cells() const { return factor.size(); }
    int slot(int door) const;    ///< position of `door` in `doors`, -1 when absent
  };

  /// `coarse_resolution` <= the grid's resolution means k = 1 (fields on the planning grid itself).
  void bind(const RouteGraph* graph, const std::string& level, const CostGrid* grid, const AreaLabels* labels,
            double coarse_resolution);
  void clear();  ///< drops every computed area
  /// Drops the areas whose cells intersect `fine_window` (cells of the planning grid). Returns how many.
  size_t invalidate(const CellWindow& fine_window);

  /// The area, computed now if needed (nullptr for a bad index).
  const Area* area(int a);
  /// The area if already computed, else nullptr.
  const Area* cached(int a) const;
  /// Door-to-door cost inside area `a` (computes the area; infinity when not connected inside it).
  double doorCost(int a, int d1, int d2);

  /// Coarse index of a fine cell in area `ar`'s window cells (-1 when not one of the area's cells).
  int localOf(const Area& ar, int fine_x, int fine_y) const;
  /// The area cell at p (grid frame), else the nearest one within 2 coarse cells; -1 when none.
  int localNear(const Area& ar, const Vec2& p) const;
  /// Least value of `field` (per cell of area `ar`) on door slot `slot`'s cells (infinity when none).
  static double atDoor(const Area& ar, const std::vector<float>& field, int slot);
  /// Cost field from a point (grid frame) over area `a`'s cells: a Dijkstra from the coarse cell of `p` (or the
  /// nearest area cell within 2 coarse cells). Empty when the area has no cell there.
  std::vector<float> fieldFrom(int a, const Vec2& p);
  /// Cost field over area `a`'s cells (already computed) from seed cells with start costs (local index, cost): a
  /// multi-source Dijkstra. Empty when the area is not computed or has no cells.
  std::vector<float> fieldFromSeeds(int a, const std::vector<std::pair<int, float>>& seeds) const;

  int factorK() const { return k_; }
  double coarseResolution() const { return k_ * (grid_ ? grid_->geometry().resolution : 0.0); }
  size_t computedAreas() const { return computed_; }
  double computeMs() const { return compute_ms_; }  ///< total time spent computing areas since bind()
  size_t bytes() const;                              ///< memory held by the computed areas

private:
  void compute(int a, Area* out) const;
  void dijkstra(const Area& ar, const std::vector<int>& seeds, float* out) const;
  /// Dijkstra from `seeds` whose costs are already in `dist` (every other cell infinity).
  void dijkstraFrom(const Area& ar, const std::vector<int>& seeds, float* dist) const;

  const RouteGraph* graph_ = nullptr;
  const CostGrid* grid_ = nullptr;
  const AreaLabels* labels_ = nullptr;
  std::string level_;
  int k_ = 1;
  GridGeometry coarse_;
  std::vector<std::unique_ptr<Area>> areas_;
  size_t computed_ = 0;
  double compute_ms_ = 0.0;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_DOOR_FIELDS_H
