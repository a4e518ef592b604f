// The hierarchical planner's A* heuristic (ROS-free, internal to osmag_planner): the coarse cost-to-go to the
// goal over the corridor's areas, read off the door fields (DoorFields).
//
// Per area, the larger of two lower bounds of the cost-to-go:
//  - the fields: in the goal's area the goal's field (or, for a goal area too large for a per-plan field, its doors
//    as landmarks); in another area of the corridor the least, over the area's near-optimal exits, of the exit
//    door's field plus the door's cost-to-go. That can miss by up to the door's width per door crossed (the field
//    reaches the door's nearest cell, the cost-to-go leaves from its best one): on floors of large rooms behind wide
//    doors the search then floods (template_b: 1 M cells expanded for a 4,000-cell path).
//  - chained through the doors' cells: the least, over the coarse cells of the exit doors into areas nearer the goal
//    (their best exit's cost-to-go is smaller), of the octile distance to that door cell plus the next area's
//    estimate there (recursively; in the goal's area, the octile distance to the goal), and over the other exits of
//    their field plus their cost-to-go (the path may leave through any of them). Exact in open convex rooms whatever
//    the doors' width (and along any path that runs monotone in x and y). In an area that is far from convex (under
//    95 % of its convex hull: a U-shaped room; a structure around rooms) the octile distance cuts across the gaps, so
//    there the chained bound is a Dijkstra over the area's coarse cells from those door cells at those values (up
//    to HierarchicalOptions::chain_dijkstra_cells coarse cells; larger areas keep the octile distance).
// An area's fields are combined the first time the search asks for one of its cells, and the chained bound of a
// coarse cell is computed when first needed, so a plan pays only for the cells it reaches. A cell's estimate is the
// area's estimate interpolated bilinearly between the four nearest coarse cell centres (smooth, so nearly
// consistent), else the value of the cell's own coarse cell.
#ifndef OSMAG_LLM_PLANNER_ROUTE_HEURISTIC_H
#define OSMAG_LLM_PLANNER_ROUTE_HEURISTIC_H

#include <cstdint>
#include <vector>

#include "osmag_llm/planner/astar.h"
#include "osmag_llm/planner/door_fields.h"

namespace osmag
{
namespace nav
{

class RouteHeuristic : public CellHeuristic
{
public:
  /// An exit of an area: the door (RouteGraph index), the area it opens into, the door's slot in the area's
  /// fields, the coarse cost from the door to the goal and the number of doors on that way.
  struct Exit
  {
    int door, other, slot;
    double rest;
    int doors;
  };

  /// `per_door`: allowance (m) taken off per door crossed; `scale`: the estimate's factor; `chain`: the chained
  /// bound too; `convex` (per area, may be empty): the area is about convex, the octile distance is its chained
  /// bound; `dijkstra_cells`: the largest other area (coarse cells) chained by a Dijkstra instead (0: none).
  RouteHeuristic(const DoorFields* f, const std::vector<int32_t>& labels, size_t areas, double per_door,
                 double scale, bool chain, const std::vector<uint8_t>& convex, size_t dijkstra_cells);
  /// The goal's area, the goal (coarse cell coordinates, fractional) and its estimate per cell (the goal's field,
  /// or a landmark bound; may be empty).
  void setGoal(int area, const DoorFields::Area* ar, double goal_cx, double goal_cy,
               const std::vector<float>& estimate);
  /// An area of the corridor, with its near-optimal exits and the least cost-to-go among them.
  void addArea(int area, std::vector<Exit> exits, double best_rest);

  double estimate(int index, int x, int y) const override;

private:
  struct Seed
  {
    int li;        ///< the area's cell
    float cx, cy;  ///< its centre (coarse cell units)
    float value;   ///< the next area's estimate there (coarse cell units)
  };
  void prepare(int area) const;
  void add(int area, const DoorFields::Area* ar, const float* field, double rest) const;
  /// The chained bound of a non-convex area for all its cells at once (a Dijkstra from its seeds).
  void chainByDijkstra(int area, const DoorFields::Area& ar) const;
  /// The estimate of area `area`'s coarse cell `li` (prepares the area; memoised).
  float value(int area, int li) const;
  /// value() of a cell of a prepared area not yet final: the chained bound in, memoised.
  float chained(int area, int li) const;
  static int sameCell(const DoorFields::Area& ar, const DoorFields::Area& other, int li);

  const DoorFields* f_;
  const std::vector<int32_t>& labels_;
  double per_door_, scale_;
  bool chain_;
  const std::vector<uint8_t>& convex_;
  size_t dijkstra_cells_;
  std::vector<std::vector<Exit>> exits_;
  std::vector<double> key_;                         ///< per area: its best exit's cost-to-go (goal area: -1)
  int goal_area_ = -1;
  double goal_cx_ = 0.0, goal_cy_ = 0.0;
  // made on first use (estimate() is const for the search)
  mutable std::vector<uint8_t> ready_;              ///< per area: its fields are combined
  mutable std::vector<const DoorFields::Area*> area_;
  mutable std::vector<std::vector<float>> combined_;  ///< per area cell: the fields' bound, then the estimate
  mutable std::vector<std::vector<uint8_t>> done_;    ///< per area cell: the estimate is final (chained bound in)
  mutable std::vector<std::vector<Seed>> seeds_;      ///< per area: the chained bound's door cells
  mutable std::vector<std::vector<const Exit*>> loose_;  ///< per area: exits not chained (their field + rest)
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_ROUTE_HEURISTIC_H
