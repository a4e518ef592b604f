// The osmAG map model (ROS-free), C++ port of src/osmag_llm/map/model.py.  Built by osmag::loadMap (loader.h).
//
// Frame `osmag`: x east, y north, metres, on the ENU tangent plane at the node tagged name=root (else the first
// node, with a warning), heights 0.  Elements keep file order; cross references are both the OSM id (string, ""
// when none) and the index into the owning vector (-1 when none).
#ifndef OSMAG_LLM_MAP_MODEL_H
#define OSMAG_LLM_MAP_MODEL_H

#include <functional>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "osmag_llm/map/errors.h"
#include "osmag_llm/map/geo.h"
#include "osmag_llm/map/geometry.h"
#include "osmag_llm/map/id_table.h"
#include "osmag_llm/map/passage_graph.h"

namespace osmag
{

using Tags = std::map<std::string, std::string, std::less<>>;  // std::less<>: find("key") builds no string

/// How a reference (parent / from / to / room) was resolved.
enum class RefHow
{
  None,        ///< "none": no reference tag and nothing to infer
  ById,        ///< "id": the tag holds the area's way id
  ByName,      ///< "name": the tag holds the area's name (same level first when names repeat)
  Inferred,    ///< "inferred": from geometry (the tag is stale, or absent for passages)
  Unresolved,  ///< "unresolved"
  Contained,   ///< "contained": semantic node without osmAG:parent, room = the smallest area containing it
};
/// "none" | "id" | "name" | "inferred" | "unresolved" | "contained" (the Python strings)
const char* toString(RefHow how);

enum class SemanticKind
{
  Object,     ///< "object": semantic_osmAG:object_name
  Viewpoint,  ///< "viewpoint": semantic_osmAG:observed_object
};
const char* toString(SemanticKind kind);

enum class OriginSource
{
  Root,       ///< "root": the node tagged name=root
  FirstNode,  ///< "first_node"
};
const char* toString(OriginSource src);

struct Node
{
  std::string id;
  double lat = 0.0;
  double lon = 0.0;
  double x = 0.0;
  double y = 0.0;
  Tags tags;
  int line = 0;
  Point point() const { return Point(x, y); }
};

struct Area
{
  std::string id;
  std::string name;
  std::string level_raw;            ///< the `level` tag as written, stripped ("" when absent)
  std::vector<std::string> levels;  ///< effective levels (own, else inherited from the parent, else {"0"})
  std::string area_type;            ///< osmAG:areaType: room | structure | outside | ""
  std::string usage;                ///< osmAG:area_usage
  bool has_height = false;
  double height = 0.0;              ///< `height`, m (when has_height)
  std::vector<std::string> node_ids;  ///< ring without the closing repeat
  Polygon polygon;                  ///< metres, osmag frame, open ring
  BBox bbox;
  Tags tags;
  int line = 0;
  std::string parent_ref;           ///< raw osmAG:parent (stripped)
  std::string parent_id;            ///< resolved parent area id ("" = none)
  int parent = -1;                  ///< index of the parent in Map::areas()
  RefHow parent_how = RefHow::None;
  std::string sid;                  ///< stable short id
  std::string description;          ///< semantic_osmAG:description
  double area_m2 = 0.0;

  /// Effective level string, ';'-joined when the area spans several levels.
  std::string level() const;
  bool isStructure() const { return area_type == "structure"; }
  bool onLevel(const std::string& level) const;
  bool contains(const Point& p) const;
  /// "way <id> '<name>'" or "way <id>"
  std::string label() const;
};

struct Passage
{
  std::string id;
  std::string name;
  std::string level_raw;
  std::vector<std::string> levels;  ///< own, else the levels both areas share, else either's, else {"0"}
  std::string passage_type;         ///< osmAG:passage_type
  std::vector<std::string> node_ids;  ///< the two end nodes
  Point a;
  Point b;
  Tags tags;
  int line = 0;
  std::string from_ref;             ///< raw osmAG:from (stripped)
  std::string to_ref;
  std::string from_id;              ///< resolved area ids ("" = none)
  std::string to_id;
  int from = -1;                    ///< indices into Map::areas()
  int to = -1;
  RefHow from_how = RefHow::None;
  RefHow to_how = RefHow::None;

  std::string level() const;
  bool onLevel(const std::string& level) const;
  Point midpoint() const { return Point(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)); }
  double width() const;
  std::string label() const;
};

struct Furniture
{
  std::string id;
  std::string name;
  std::string furniture_type;
  std::vector<std::string> node_ids;
  Polygon polygon;   ///< without the closing repeat when closed
  bool closed = false;
  Tags tags;
  std::string parent_ref;
  int line = 0;
};

struct SemanticNode
{
  std::string id;                     ///< OSM node id
  std::string sid;                    ///< stable short id (o... / v...)
  SemanticKind kind = SemanticKind::Object;
  std::string label;                  ///< object name, or the viewpoint's observed list as written (stripped)
  std::vector<std::string> observed;  ///< viewpoint: the list items; object: {label}
  double x = 0.0;
  double y = 0.0;
  double lat = 0.0;
  double lon = 0.0;
  std::string level;
  std::string room_id;                ///< area id ("" = none)
  int room = -1;                      ///< index into Map::areas()
  RefHow room_how = RefHow::None;
  Tags tags;
  bool has_z = false;
  double z = 0.0;                     ///< semantic_osmAG:z, m above the floor
  bool has_yaw = false;
  double yaw = 0.0;                   ///< semantic_osmAG:yaw, rad CCW from +x
  int line = 0;
  Point point() const { return Point(x, y); }
};

struct RefStats
{
  int by_id = 0;
  int by_name = 0;
  int inferred = 0;
  int unresolved = 0;
  void add(RefHow how);
};

namespace detail
{
class MapBuilder;
}

/// A loaded osmAG / semantic-osmAG map.  Immutable after loading; cheap queries; copyable.
class Map
{
public:
  Map() = default;

  const std::string& path() const { return path_; }
  double originLat() const { return frame_.originLat(); }
  double originLon() const { return frame_.originLon(); }
  OriginSource originSource() const { return origin_source_; }
  /// WGS84 <-> osmag frame of this map.
  const GeoFrame& frame() const { return frame_; }

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Area>& areas() const { return areas_; }
  const std::vector<Passage>& passages() const { return passages_; }
  const std::vector<Furniture>& furniture() const { return furniture_; }
  /// In node file order; each has a distinct sid.
  const std::vector<SemanticNode>& semanticNodes() const { return semantic_; }
  const std::vector<MapWarning>& warnings() const { return warnings_; }
  const RefStats& refStats() const { return ref_stats_; }
  /// Counts per warning code.
  std::map<std::string, int> warningCodes() const;
  /// For a map built from a text made of two files (the observations overlay, observations.cpp): every element's
  /// and warning's line becomes `where(line)`'s line in its own file (0: unknown); a warning about an element of
  /// the second file (`where(line).second`) names that file and line in its element ("obs.osm:4: node -12").
  void relocateLines(const std::function<std::pair<int, bool>(int)>& where, const std::string& second_file);

  // ---- lookups by id (nullptr / -1 when absent) ----
  const Node* node(const std::string& id) const;
  const Area* area(const std::string& id) const;
  int areaIndex(const std::string& id) const;
  const Passage* passage(const std::string& id) const;
  int passageIndex(const std::string& id) const;
  const SemanticNode* semanticBySid(const std::string& sid) const;
  const Area* areaBySid(const std::string& sid) const;

  // ---- queries (the Python OsmagMap methods; areas / passages as indices) ----
  /// Every level of an area or passage, sorted (numeric first).
  std::vector<std::string> levels() const;
  std::vector<int> areasOnLevel(const std::string& level) const;
  std::vector<int> passagesOnLevel(const std::string& level) const;
  /// The parent tree: children of area `area`, in file order.
  const std::vector<int>& children(int area) const { return children_.at(static_cast<size_t>(area)); }
  std::vector<int> topAreas() const;
  /// Parent, grandparent, ... of area `area`.
  std::vector<int> ancestors(int area) const;
  std::vector<int> leafAreas() const;
  /// Areas whose id, stable id or name equals `name_or_id` (on `level` when not empty).
  std::vector<int> findAreas(const std::string& name_or_id, const std::string& level = "") const;
  /// The smallest area containing p (on `level` when not empty), non-structure areas first when rooms_first;
  /// ties by area id.  -1 when none.
  int areaAt(const Point& p, const std::string& level = "", bool rooms_first = true) const;
  /// Semantic nodes (indices into semanticNodes()) whose room is area `area`.
  std::vector<int> semanticIn(int area) const;
  /// (from area, to area, passage) for passages whose both ends resolved to different areas: graph().edges().
  const std::vector<GraphEdge>& graphEdges() const { return graph_.edges(); }
  const PassageGraph& graph() const { return graph_; }
  /// Bounding box of all area polygons (of all nodes when there is no area).
  BBox bbox() const;

private:
  friend class detail::MapBuilder;

  std::string path_;
  GeoFrame frame_;
  OriginSource origin_source_ = OriginSource::Root;
  std::vector<Node> nodes_;
  std::vector<Area> areas_;
  std::vector<Passage> passages_;
  std::vector<Furniture> furniture_;
  std::vector<SemanticNode> semantic_;
  std::vector<MapWarning> warnings_;
  RefStats ref_stats_;
  IdTable node_index_, area_index_, passage_index_;  // positions in nodes_ / areas_ / passages_ by id
  std::unordered_map<std::string, int> semantic_index_;
  std::vector<std::vector<int>> children_;
  PassageGraph graph_;
};

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_MODEL_H
