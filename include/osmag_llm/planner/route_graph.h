// What the planners need to know of an osmAG map, independent of the map model's classes (ROS-free):
// areas (polygons, levels, type, usage), doors (passages joining two areas) and semantic targets (object and
// viewpoint nodes). map_adapter.h builds one from an osmag::Map; tests build small ones by hand.
//
// AreaLabels assigns each grid cell of one level to the area that contains its centre: the smallest non-structure
// area, else the smallest structure (the same rule as Map::areaAt / OsmagMap.area_at).
#ifndef OSMAG_LLM_PLANNER_ROUTE_GRAPH_H
#define OSMAG_LLM_PLANNER_ROUTE_GRAPH_H

#include <cstdint>
#include <string>
#include <vector>

#include "osmag_llm/map/levels.h"
#include "osmag_llm/map/polygon_ops.h"
#include "osmag_llm/planner/nav_grid.h"

namespace osmag
{
namespace nav
{

/// True when two level strings name the same level ("1" == "1.0"): the map model's (map/levels.h, library
/// osmag_core, which the planner links; it does not link the map model).
using osmag::sameLevel;
bool onLevel(const std::vector<std::string>& levels, const std::string& level);

using geom::polygonArea;  // the polygon formulas: map/polygon_ops.h
using geom::polygonCentroid;
using geom::pointInPolygon;
using geom::pointSegmentDistance;

struct RouteArea
{
  std::string id;         ///< OSM way id
  std::string sid;        ///< stable short id (r...), may be empty
  std::string name;
  std::string area_type;  ///< room | structure | outside | ""
  std::string usage;      ///< osmAG:area_usage (stairs, elevator, corridor, ...)
  std::vector<std::string> levels;
  std::vector<Vec2> polygon;  ///< open ring, metres, osmag frame
  double area_m2 = 0.0;       ///< filled by RouteGraph::finalize()
  double hull_fill = 0.0;     ///< area_m2 / the area of the polygon's convex hull (1 = convex); filled by finalize()
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;

  bool isStructure() const { return area_type == "structure"; }
  /// Stairs or elevator (usage, case-insensitive: stairs, stair, staircase, steps, elevator, lift) on >= 2 levels.
  bool isLevelConnector() const;
  std::string label() const;  ///< "name (way id)"
};

struct RouteDoor
{
  std::string id;
  std::string name;
  int area_a = -1;  ///< area indices; a door joins two different areas
  int area_b = -1;
  Vec2 a, b;        ///< the passage segment
  std::vector<std::string> levels;

  Vec2 midpoint() const { return Vec2(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)); }
  double width() const { return distance(a, b); }
  int other(int area) const { return area == area_a ? area_b : (area == area_b ? area_a : -1); }
};

struct SemanticTarget
{
  std::string sid;    ///< stable short id (o... / v...)
  std::string kind;   ///< "object" | "viewpoint"
  std::string label;
  Vec2 position;
  bool has_yaw = false;
  double yaw = 0.0;   ///< viewpoint heading, rad, CCW from +x
  std::string level;
  int area = -1;      ///< the room it belongs to (index), -1 none
  bool isViewpoint() const { return kind == "viewpoint"; }
};

class RouteGraph
{
public:
  std::vector<RouteArea> areas;
  std::vector<RouteDoor> doors;
  std::vector<SemanticTarget> targets;

  /// Computes areas' m2 and boxes and the door lists. Call after filling the vectors.
  void finalize();
  /// Moves every polygon, door and target by the 2-D rigid transform p' = R(yaw) p + (tx, ty) (into another frame,
  /// e.g. a costmap's) and finalizes again.
  void transform(double tx, double ty, double yaw);

  /// Doors (indices) opening onto area `area`.
  const std::vector<int>& doorsOf(int area) const { return doors_of_.at(static_cast<size_t>(area)); }
  /// Doors of `area` that are on `level`.
  std::vector<int> doorsOf(int area, const std::string& level) const;
  /// Areas whose id, stable id or name equals `key` (on `level` when not empty), in file order.
  std::vector<int> findAreas(const std::string& key, const std::string& level = "") const;
  /// The smallest area on `level` containing p, rooms before structures; -1 when none.
  int areaAt(const Vec2& p, const std::string& level) const;
  /// Semantic target by stable id; nullptr when unknown.
  const SemanticTarget* findTarget(const std::string& sid) const;
  /// Every level of the areas, in order of first appearance.
  std::vector<std::string> levels() const;

private:
  std::vector<std::vector<int>> doors_of_;
};

/// Per-cell area index of one level of a RouteGraph on a grid.
class AreaLabels
{
public:
  AreaLabels() = default;
  AreaLabels(const RouteGraph& graph, const std::string& level, const GridGeometry& geometry)
  {
    build(graph, level, geometry);
  }
  void build(const RouteGraph& graph, const std::string& level, const GridGeometry& geometry);

  const std::vector<int32_t>& labels() const { return labels_; }
  int32_t at(int index) const { return labels_[static_cast<size_t>(index)]; }
  const GridGeometry& geometry() const { return geometry_; }
  const std::string& level() const { return level_; }
  /// Label of the cell containing p, else of the nearest labelled cell within `radius` m; -1 when none.
  int32_t labelNear(const Vec2& p, double radius) const;
  /// Number of cells of each area (index).
  const std::vector<size_t>& cellCounts() const { return counts_; }

private:
  GridGeometry geometry_;
  std::string level_;
  std::vector<int32_t> labels_;
  std::vector<size_t> counts_;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_ROUTE_GRAPH_H
