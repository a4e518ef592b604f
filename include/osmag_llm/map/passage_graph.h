// The passage graph of an osmAG map, for coarse routes over areas (new in C++: the Python model has only the edge
// list, Map::graphEdges() / OsmagMap.graph_edges()).
//
// Two views of the same passages:
//  * area graph: vertices are areas (indices into Map::areas()), edges are the passages whose both ends resolved to
//    two different areas (the Python graph_edges(), in passage file order);
//  * door graph: vertices are those passages ("doors", indices into Map::passages()), placed at their midpoints;
//    two doors are linked when they open onto the same area, with weight = the straight-line distance between the
//    two door midpoints (an optimistic in-area travel distance: walls inside the area are not known here).
//    A coarse route start -> goal is then: start point -> each door of the start area (straight line), door ->
//    door over doorLinks(), doors of the goal area -> goal point.  Two doors sharing both areas are linked once per
//    shared area (same weight).
// Passages with an unresolved end, or both ends on one area, are not doors (isDoor() false).
#ifndef OSMAG_LLM_MAP_PASSAGE_GRAPH_H
#define OSMAG_LLM_MAP_PASSAGE_GRAPH_H

#include <vector>

#include "osmag_llm/map/geometry.h"

namespace osmag
{

struct Area;
struct Passage;

/// One edge of the area graph: areas `from_area` and `to_area` (the passage's from / to) joined by `passage`.
struct GraphEdge
{
  int from_area;
  int to_area;
  int passage;
};

/// A neighbour of an area: `area` reached through `passage`.
struct AreaLink
{
  int passage;
  int area;
};

/// An edge of the door graph: door `door` reached from another door through `area`, `distance` metres away.
struct DoorLink
{
  int door;
  int area;
  double distance;
};

class PassageGraph
{
public:
  PassageGraph() = default;
  PassageGraph(const std::vector<Area>& areas, const std::vector<Passage>& passages);

  size_t numAreas() const { return neighbours_.size(); }
  size_t numPassages() const { return is_door_.size(); }

  /// Area-graph edges, in passage file order.
  const std::vector<GraphEdge>& edges() const { return edges_; }
  /// Neighbours of area `area` (index), in passage file order.
  const std::vector<AreaLink>& neighbours(int area) const { return neighbours_.at(static_cast<size_t>(area)); }
  /// Doors (passage indices) opening onto area `area`, in passage file order.
  const std::vector<int>& doors(int area) const { return doors_.at(static_cast<size_t>(area)); }

  bool isDoor(int passage) const { return is_door_.at(static_cast<size_t>(passage)); }
  /// Midpoint of passage `passage` (any passage, door or not).
  const Point& doorPoint(int passage) const { return door_point_.at(static_cast<size_t>(passage)); }
  /// Door-graph edges out of door `door` (empty for a passage that is not a door), built on each call from the
  /// door's areas (O(doors of those areas)): a corridor with k doors would hold k^2 links if they were stored
  /// (7.5 GB at 50,000 rooms).
  std::vector<DoorLink> doorLinks(int door) const;
  /// Straight-line distance between the midpoints of doors `a` and `b` of area `area`; -1 when one of them does not
  /// open onto that area.  0 for a == b.
  double inAreaDistance(int area, int a, int b) const;

private:
  std::vector<GraphEdge> edges_;
  std::vector<std::vector<AreaLink>> neighbours_;
  std::vector<std::vector<int>> doors_;
  std::vector<bool> is_door_;
  std::vector<Point> door_point_;
  std::vector<std::pair<int, int>> door_areas_;
};

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_PASSAGE_GRAPH_H
