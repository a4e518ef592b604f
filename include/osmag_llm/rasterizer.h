// osmag::Rasterizer: one level of an osmAG map -> an occupancy grid (ROS-free; library osmag_render).
// docs/rendering.md has the rules with pictures; in short:
//
//   * Pixel convention.  A GridSpec is an axis-aligned grid in the frame of the input (the osmag frame unless the
//     input was transformed): cell (i, j), i = column (x), j = row (y), row 0 at the SOUTH (min y) edge, index
//     j * width + i (nav_msgs/OccupancyGrid and costmap_2d order).  Cell (i, j) is the square
//     [ox + i r, ox + (i+1) r] x [oy + j r, oy + (j+1) r]; (ox, oy) = `origin` is the corner of cell (0, 0)
//     (OccupancyGrid info.origin); its centre is (ox + (i + 0.5) r, oy + (j + 0.5) r).  Every decision is taken
//     at cell centres except the 4-connected wall core (below).
//   * Values (OccupancyGrid): free 0, lethal 100, unknown -1.
//   * Outside every area: `outside` (unknown | lethal | free).  Cell centre inside an area (the even-odd rule of
//     osmag::pointInPolygon, bit for bit): free.
//   * Walls: every area outline edge is a wall centred on the edge.  A cell is a wall cell of edge e when its centre
//     is within wall_thickness / 2 of e, or when its closed square touches e (so walls are 4-connected and no
//     8-connected path slips through diagonally, whatever the resolution).  Walls are drawn after every fill, so
//     no area (a parent, a floor / building outline) ever erases another area's walls.
//   * Passages: an open passage (segment a-b) removes, from the walls along it (edges within
//     parallel_tolerance_deg of its direction, or lying inside its box), the cells whose centre projects onto
//     [a, b] and lies within the carve depth of the segment; those cells become free.  The depth on each side is
//     the first point (probed every half cell from max(wall_thickness / 2, 0.75 r) + passage_margin up to
//     max_passage_depth) that is inside an area and clear of every wall, so doors through double walls or gaps
//     between two areas' outlines open too; walls across the passage (perpendicular) stay.
//   * Closed passages are not carved and their segment is drawn as a wall.
//   * Furniture (closed rings filled + outline, open ways as lines) lethal when furniture_lethal, drawn last.
#ifndef OSMAG_LLM_RASTERIZER_H
#define OSMAG_LLM_RASTERIZER_H

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "osmag_llm/map/geometry.h"
#include "osmag_llm/render/transform2d.h"

namespace osmag
{

/// Cell values of a rendered grid (nav_msgs/OccupancyGrid).
constexpr int8_t kCellFree = 0;
constexpr int8_t kCellLethal = 100;
constexpr int8_t kCellUnknown = -1;

/// What lies outside every area.
enum class OutsidePolicy
{
  Unknown,
  Lethal,
  Free,
};
/// "unknown" | "lethal" | "free"
const char* toString(OutsidePolicy policy);
/// Parses "unknown" | "lethal" | "free" (case-insensitive); false otherwise (`out` untouched).
bool parseOutsidePolicy(const std::string& text, OutsidePolicy* out);

enum class RenderAreaKind
{
  Room,       ///< osmAG:areaType=room or untyped
  Structure,  ///< osmAG:areaType=structure (building / floor outline)
  Outside,    ///< osmAG:areaType=outside
};
const char* toString(RenderAreaKind kind);

/// Axis-aligned box; empty until a point is added.
struct Extent
{
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();

  bool empty() const { return !(min_x <= max_x && min_y <= max_y); }
  void add(const Point& p);
  void add(const Extent& e);
  double width() const { return empty() ? 0.0 : max_x - min_x; }
  double height() const { return empty() ? 0.0 : max_y - min_y; }
};

// ------------------------------------------------------------------------------------------ plain render input
struct RenderArea
{
  std::string id;
  std::string name;
  RenderAreaKind kind = RenderAreaKind::Room;
  Polygon polygon;  ///< open ring, >= 3 points
};

struct RenderPassage
{
  std::string id;
  std::string name;
  Point a;
  Point b;
  bool closed = false;
};

struct RenderFurniture
{
  std::string id;
  std::string name;
  Polygon polygon;   ///< ring (open, closing edge implied) when closed_ring, else a polyline
  bool closed_ring = true;
};

/// Everything of one level the rasterizer looks at (areas, passages and furniture already filtered to the level).
struct RenderInput
{
  std::string level;
  std::vector<RenderArea> areas;
  std::vector<RenderPassage> passages;
  std::vector<RenderFurniture> furniture;

  /// Box of every area and furniture point.
  Extent extent() const;
  /// Every point p -> t.apply(p) (e.g. osmag -> the costmap's frame with map_to_osmag.inverse()).
  void transform(const Transform2D& t);
  /// Sets `closed` on the passages whose id or name is in `refs` and clears it on the others.  Returns the refs
  /// that matched no passage of this input.
  std::vector<std::string> setClosed(const std::vector<std::string>& refs);
};

// ------------------------------------------------------------------------------------------------------ grid
struct GridSpec
{
  double origin_x = 0.0;    ///< corner of cell (0, 0), the min-x / min-y corner of the grid
  double origin_y = 0.0;
  double resolution = 0.05; ///< m per cell
  int width = 0;            ///< cells along x
  int height = 0;           ///< cells along y

  std::size_t size() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  double centreX(int i) const { return origin_x + (i + 0.5) * resolution; }
  double centreY(int j) const { return origin_y + (j + 0.5) * resolution; }
  /// The cell containing (x, y) (floor); false when outside the grid (i, j still written).
  bool worldToCell(double x, double y, int* i, int* j) const;
  bool operator==(const GridSpec& o) const;
  bool operator!=(const GridSpec& o) const { return !(*this == o); }

  /// The grid covering `extent` grown by `padding` on every side, its cell boundaries on multiples of `resolution`
  /// (origin = floor((min - padding) / r) * r), so the grids of all levels of a map line up cell for cell.
  /// Throws std::invalid_argument for an empty extent or resolution <= 0.
  static GridSpec fit(const Extent& extent, double resolution, double padding);
};

struct Grid
{
  GridSpec spec;
  std::vector<int8_t> data;  ///< spec.size() values, index j * width + i

  int8_t at(int i, int j) const { return data[static_cast<std::size_t>(j) * spec.width + i]; }
  int8_t& at(int i, int j) { return data[static_cast<std::size_t>(j) * spec.width + i]; }
};

struct GridStats
{
  std::size_t free = 0;
  std::size_t lethal = 0;
  std::size_t unknown = 0;
  std::size_t other = 0;
};
GridStats countCells(const Grid& grid);

// ------------------------------------------------------------------------------------------------ rasterizer
struct RenderOptions
{
  double wall_thickness = 0.10;          ///< m, centred on each outline edge
  double passage_margin = 0.05;          ///< m, added to the minimal carve depth on each side of a passage
  double max_passage_depth = 0.60;       ///< m, the farthest a passage is carved on each side looking for free space
  double parallel_tolerance_deg = 20.0;  ///< a wall edge within this angle of a passage is opened by it
  OutsidePolicy outside = OutsidePolicy::Unknown;
  bool furniture_lethal = true;          ///< false: furniture ignored
  std::size_t max_cells = 200u * 1000u * 1000u;  ///< render() refuses larger grids (std::length_error)
};

/// How one passage was carved (Rasterizer::carves(), for tests and diagnostics).
struct PassageCarve
{
  std::string id;
  bool closed = false;
  double depth_left = 0.0;   ///< m, on the side of the normal n = (-(b-a).y, (b-a).x) / |b-a|
  double depth_right = 0.0;  ///< m, the other side
  bool left_reaches_area = false;   ///< the probe found free area interior on that side (else the minimal depth)
  bool right_reaches_area = false;
};

/// Renders RenderInputs.  Holds scratch buffers: re-rendering the same input into a grid of the same size allocates
/// nothing.
/// Not thread-safe (one Rasterizer per thread).
class Rasterizer
{
public:
  explicit Rasterizer(const RenderOptions& options = RenderOptions());
  ~Rasterizer();
  Rasterizer(const Rasterizer& other);
  Rasterizer& operator=(const Rasterizer& other);

  const RenderOptions& options() const { return options_; }
  void setOptions(const RenderOptions& options) { options_ = options; }

  /// Renders `input` over `spec` into `out` (out->data is resized to spec.size(); no allocation when it already
  /// has that size).  `spec` may be any window: geometry outside it is clipped.  Throws std::invalid_argument for
  /// resolution <= 0 or a negative size, std::length_error above options().max_cells.
  void render(const RenderInput& input, const GridSpec& spec, Grid* out);
  Grid render(const RenderInput& input, const GridSpec& spec);

  /// The carve of every passage of the last render(), in input order.
  const std::vector<PassageCarve>& carves() const { return carves_; }

private:
  struct Scratch;  // buffers reused from render to render (rasterizer.cpp)
  RenderOptions options_;
  std::vector<PassageCarve> carves_;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace osmag

#endif  // OSMAG_LLM_RASTERIZER_H
