// Hierarchical planning on one level (ROS-free): a coarse route over the osmAG passage graph, then grid A*
// restricted to the areas of that route, with a fallback to full-grid A* when the restricted corridor has no path.
//
// Coarse route: Dijkstra over the open doors of the level, a vertex per (door, side crossed into). The start reaches
// every door of its area (straight line to the door midpoint), a door reaches the other doors of the area it opens
// into, and the doors of the goal's area reach the goal (straight line). Door-to-door costs inside an area are, with
// DoorMetric::kGrid (the default), the grid cost between the two doors within that area (DoorFields: a Dijkstra per
// door over the area's cells of a coarse grid, computed when a plan first needs the area and cached; doors an area
// does not connect inside are not linked), else the straight line between their midpoints. The coarse search is an
// A* (straight line as the bound) that expands no state beyond the slack, so a plan computes only the areas near
// its route. A door is open when a traversable cell lies on its segment, so closed passages and
// blocked doors are routed around. The corridor handed to A* is every area on a coarse route at most
// (1 + route_slack) times the best one (forward + backward Dijkstra), so near-ties are all searched.
// With route_heuristic, the restricted A* is guided by the coarse cost-to-go (src/lib/planner/route_heuristic.h): the
// larger of the door fields (an exit door's field plus the door's cost-to-go, minus a per-door allowance for the
// coarse grid's discretisation; in the goal's area a field from the goal) and a bound chained towards the goal
// through the exit doors' cells (the octile distance to them, or a Dijkstra in areas far from convex, plus the next
// area's estimate there), tight even through wide doors. Each area's estimate is made when the search first reaches
// it. The search takes the larger of that and the octile distance: an almost exact estimate, so the search expands
// little more than the path's cells.
#ifndef OSMAG_LLM_PLANNER_HIERARCHICAL_PLANNER_H
#define OSMAG_LLM_PLANNER_HIERARCHICAL_PLANNER_H

#include <string>
#include <vector>

#include "osmag_llm/planner/astar.h"
#include "osmag_llm/planner/door_fields.h"
#include "osmag_llm/planner/route_graph.h"

namespace osmag
{
namespace nav
{

class RouteHeuristic;

enum class DoorMetric
{
  kStraight,  ///< midpoint to midpoint
  kGrid,      ///< grid cost inside the area (precomputed per level)
};

struct HierarchicalOptions
{
  bool enabled = true;       ///< false: plain full-grid A*
  double route_slack = 0.15; ///< corridor = areas of every coarse route <= (1 + route_slack) * the best
  int corridor_expand = 0;   ///< also admit areas this many doors away from the corridor's areas
  bool route_heuristic = true;  ///< guide the restricted A* by the coarse cost-to-go (see above)
  /// Weight of the restricted A*'s heuristic: its path costs at most this times the best path of the corridor
  /// (bounded-suboptimal A*); 1 = optimal within the corridor, slower.
  double heuristic_weight = 1.03;
  bool fallback = true;      ///< full-grid A* when the restricted search fails
  /// The route heuristic's estimate is scaled by this and lowered by field_allowance coarse cells per door crossed
  /// (the coarse fields are not exact lower bounds of the fine costs).
  double field_scale = 1.0;
  double field_allowance = 0.0;
  bool reopen = false;  ///< reopen closed cells reached cheaper (the field estimate is not exactly consistent)
  /// Chain the route heuristic through the exit doors' cells (route_heuristic.h): tight across wide doors.
  bool chain_fields = true;
  /// Largest non-convex area (coarse cells) whose chained bound is a per-plan Dijkstra (0: the octile distance in
  /// every area).
  size_t chain_dijkstra_cells = 120000;
  double area_snap = 1.0;    ///< m: a start / goal outside every area takes the label of the nearest area cell
};

struct CoarseRoute
{
  bool ok = false;
  std::vector<int> areas;  ///< start area, ..., goal area (indices into RouteGraph::areas)
  std::vector<int> doors;  ///< the doors between them (areas.size() - 1)
  double length = 0.0;     ///< coarse cost start -> doors -> goal (m, weighted like the grid)
  std::vector<int> corridor;  ///< every area of a coarse route within the slack (includes `areas`)
  /// Per door state (2 * door + side: crossed into area_a / area_b): coarse cost from the door to the goal and the
  /// number of doors on that way (filled when slack > 0; infinity / -1 when the goal is not reachable from there).
  std::vector<double> to_goal;
  std::vector<int> to_goal_doors;
  /// Per door state: on a coarse route within the slack (these doors guide the route heuristic).
  std::vector<uint8_t> near_optimal;
  /// kGrid: the goal area's cost field from the goal (DoorFields::fieldFrom; empty when not computed).
  std::vector<float> goal_field;
};

struct HierarchicalResult
{
  PlanResult plan;          ///< the path (status / message / cells / points / cost / length / expanded)
  std::string mode;         ///< "full", "same_area", "route", "fallback", "full_no_area"
  std::string note;         ///< why the fallback ran, ...
  CoarseRoute route;
  int start_area = -1;
  int goal_area = -1;
  double coarse_ms = 0.0;   ///< coarse route search
  double total_ms = 0.0;    ///< everything (coarse + restricted + fallback)
  size_t expanded_total = 0;  ///< cells expanded by every A* run of this call
  size_t areas_computed = 0;  ///< areas whose door costs this call computed (lazy set-up)
  double areas_ms = 0.0;      ///< time of that (part of total_ms)
};

class HierarchicalPlanner
{
public:
  HierarchicalPlanner() = default;

  /// Binds a level of `graph` to `grid` (both must outlive the planner) and labels the cells by area. The in-area
  /// door costs (kGrid) are computed per area when a plan first needs them (DoorFields).
  void setLevel(const RouteGraph* graph, const std::string& level, const CostGrid* grid,
                DoorMetric metric = DoorMetric::kGrid);
  /// Plain A* only (no graph).
  void setGrid(const CostGrid* grid);
  /// Re-labels the cells and drops every cached door cost, after the static grid changed (or was resized).
  /// Overlay obstacles need not: they only raise costs, doors are checked for blockage at every plan and a blocked
  /// corridor falls back to full A*.
  void relabel();
  /// Drops the cached door costs of the areas touching `window` (cells changed there). Returns how many.
  size_t invalidate(const CellWindow& window);
  /// Resolution of the door fields (m; default 0.2; <= the grid's: the grid itself). Takes effect at relabel().
  void setCoarseResolution(double r) { coarse_resolution_ = r; }
  DoorMetric doorMetric() const { return metric_; }
  /// Cost between doors d1 and d2 inside area `area` (infinity when not connected inside it); computes the area.
  double doorCost(int area, int d1, int d2) const;
  /// Milliseconds spent by the last relabel() (area labels; door costs are computed later, see doorFields()).
  double setupMs() const { return setup_ms_; }
  const DoorFields& doorFields() const { return fields_; }

  const RouteGraph* graph() const { return graph_; }
  const std::string& level() const { return level_; }
  const CostGrid* grid() const { return grid_; }
  const AreaLabels& labels() const { return labels_; }
  bool hasGraph() const { return graph_ != nullptr; }
  AStar& astar() { return astar_; }

  HierarchicalResult plan(const Vec2& start, const Vec2& goal, const PlanOptions& opt = PlanOptions(),
                          const HierarchicalOptions& hopt = HierarchicalOptions());

  /// The coarse route between two points of areas sa and ga on this level (ok false when none).
  CoarseRoute coarseRoute(const Vec2& start, int sa, const Vec2& goal, int ga, double slack = 0.0) const;
  /// True when door `d` is on this level and some cell on its segment is traversable.
  bool doorOpen(int d) const;
  /// A traversable point in area `a` (nearest such cell centre to the area's centroid); false when none.
  bool pointInArea(int a, Vec2* out) const;

private:
  HierarchicalResult planImpl(const Vec2& start, const Vec2& goal, const PlanOptions& opt,
                              const HierarchicalOptions& hopt);
  /// The goal area's estimate: the goal's field, else its doors as landmarks (empty when neither).
  std::vector<float> goalEstimate(const HierarchicalResult& hr, const Vec2& goal) const;
  /// Hands the corridor's areas (not the goal's) and their near-optimal exits to the heuristic.
  void addRouteAreas(const HierarchicalResult& hr, const AreaFilter& filter, RouteHeuristic* heur);
  const RouteGraph* graph_ = nullptr;
  const CostGrid* grid_ = nullptr;
  std::string level_;

  AreaLabels labels_;
  AStar astar_;
  DoorMetric metric_ = DoorMetric::kGrid;
  double coarse_resolution_ = 0.2;
  mutable DoorFields fields_;  ///< a cache: filled by the (logically const) route queries
  std::vector<std::vector<int>> area_doors_;
  std::vector<uint8_t> convex_;  ///< per area: >= 95 % of its hull, not a structure (the heuristic's octile case)
  double setup_ms_ = 0.0;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_HIERARCHICAL_PLANNER_H
