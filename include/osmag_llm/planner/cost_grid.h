// Traversal costs for the planners: an occupancy grid inflated by the robot's radius plus a margin (ROS-free).
//
// Obstacles are the occupied cells of the base grid (value >= lethal_threshold), the cells of the overlay (depth /
// laser obstacles, see obstacle_overlay.h) and -- with the `lethal` unknown policy -- unknown cells. For each cell,
// d = the Euclidean distance between its centre and the nearest obstacle cell centre (exact distance transform):
//   d <  robot_radius                       -> blocked (the robot's centre may not be there)
//   robot_radius <= d <= robot_radius+margin -> cost level 254 * (robot_radius + margin - d) / margin, 0..254
//   farther                                  -> cost 0
// Entering a cell with cost c over a step of length L (metres) costs L * (1 + cost_scale * c / 254), plus
// L * unknown_penalty on an unknown cell under the `penalty` policy. The factor is >= 1, so the octile distance is
// an admissible A* heuristic. The overlay can be replaced window by window; costs are then recomputed only within
// reach of that window (the result is identical to a full recomputation).
#ifndef OSMAG_LLM_PLANNER_COST_GRID_H
#define OSMAG_LLM_PLANNER_COST_GRID_H

#include <cstdint>
#include <string>
#include <vector>

#include "osmag_llm/planner/nav_grid.h"

namespace osmag
{
namespace nav
{

/// What unknown cells (value -1, e.g. outside every area) are to the planner.
enum class UnknownPolicy
{
  kLethal,   ///< obstacles (and inflated like walls): the default, as move_base's allow_unknown: false
  kFree,     ///< free space
  kPenalty,  ///< traversable at an extra cost (unknown_penalty per metre)
};

/// "lethal" | "free" | "penalty"; false for anything else.
bool parseUnknownPolicy(const std::string& text, UnknownPolicy* out);
const char* unknownPolicyName(UnknownPolicy p);

struct CostParams
{
  double robot_radius = 0.30;      ///< m; cells closer than this to an obstacle are blocked
  double inflation_margin = 0.25;  ///< m; beyond robot_radius the cost decays linearly to 0 over this distance
  double cost_scale = 3.0;         ///< extra step factor at robot_radius (1 + cost_scale); 0 = pure distance
  UnknownPolicy unknown = UnknownPolicy::kLethal;
  double unknown_penalty = 2.0;    ///< extra step factor on unknown cells under kPenalty
  int lethal_threshold = 65;       ///< base grid values >= this are occupied (map_server's occupied_thresh 0.65)

  /// Largest robot_radius + inflation_margin accepted (m).
  static constexpr double kMaxReach = 20.0;
  /// "" when usable, else one line naming the bad field and its value: robot_radius and inflation_margin finite,
  /// >= 0 and together <= kMaxReach and <= 100000 cells at `resolution`; cost_scale, unknown_penalty finite >= 0.
  std::string validate(double resolution) const;
};

/// A rectangle of cells, inclusive; empty when x1 < x0.
struct CellWindow
{
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  CellWindow() = default;
  CellWindow(int ax0, int ay0, int ax1, int ay1) : x0(ax0), y0(ay0), x1(ax1), y1(ay1) {}
  bool empty() const { return x1 < x0 || y1 < y0; }
  bool contains(int x, int y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
  int width() const { return empty() ? 0 : x1 - x0 + 1; }
  int height() const { return empty() ? 0 : y1 - y0 + 1; }
  CellWindow grown(int n) const { return CellWindow(x0 - n, y0 - n, x1 + n, y1 + n); }
  CellWindow clipped(const GridGeometry& g) const;
  void add(int x, int y);
  void add(const CellWindow& o);
};

class CostGrid
{
public:
  static constexpr uint8_t kBlocked = 255;
  static constexpr uint8_t kMaxCost = 254;

  CostGrid() = default;
  CostGrid(const NavGrid& grid, const CostParams& params) { reset(grid, params); }

  /// Takes a copy of `grid`, clears the overlay and computes every cost. Throws std::invalid_argument (the message
  /// of CostParams::validate) for bad parameters or a bad resolution.
  void reset(const NavGrid& grid, const CostParams& params);
  /// New parameters, same grid and overlay (throws as reset()).
  void setParams(const CostParams& params);
  /// Takes the costs of a costmap_2d costmap (row-major, costmap_2d order) instead of inflating: 254 (lethal) and
  /// 253 (inscribed) are blocked; 255 (no information) is blocked unless allow_unknown (then cost 0 plus
  /// unknown_penalty); 1..252 scale to the cost levels. The overlay functions must not be used on such a grid.
  void resetFromCostmap(const GridGeometry& geometry, const unsigned char* costs, double cost_scale,
                        bool allow_unknown, double unknown_penalty = 0.0);
  /// After resetFromCostmap(): takes the cells of `window` (inclusive, clipped) again from `costs` (the whole
  /// costmap, same geometry), with the parameters of the reset.
  void updateFromCostmap(const CellWindow& window, const unsigned char* costs);

  const GridGeometry& geometry() const { return base_.geometry; }
  const CostParams& params() const { return params_; }
  const NavGrid& base() const { return base_; }
  bool valid() const { return base_.geometry.width > 0 && base_.geometry.height > 0; }

  /// 0..254, or kBlocked.
  uint8_t cost(int index) const { return cost_[static_cast<size_t>(index)]; }
  bool blocked(int index) const { return cost_[static_cast<size_t>(index)] == kBlocked; }
  bool blocked(const Cell& c) const { return !geometry().contains(c) || blocked(geometry().index(c)); }
  /// An obstacle cell (occupied in the base grid, in the overlay, or unknown under kLethal).
  bool obstacle(int index) const { return (flags_[static_cast<size_t>(index)] & kObstacleBit) != 0; }
  /// Occupied in the base grid or the overlay (what blocks a line of sight; unknown does not).
  bool occupied(int index) const { return (flags_[static_cast<size_t>(index)] & (kOccupiedBit | kOverlayBit)) != 0; }
  bool unknown(int index) const { return (flags_[static_cast<size_t>(index)] & kUnknownBit) != 0; }
  bool overlay(int index) const { return (flags_[static_cast<size_t>(index)] & kOverlayBit) != 0; }
  /// Step factor for entering the cell (>= 1; +infinity for blocked cells).
  double factor(int index) const { return cell_factor_[static_cast<size_t>(index)]; }
  /// factor() of every cell (row-major): what A* reads.
  const float* factors() const { return cell_factor_.data(); }

  /// Replaces the overlay inside `window` (cells, inclusive, clipped to the grid) by `lethal` (window-sized,
  /// row-major, bottom row first, non-zero = obstacle) and recomputes the costs it can affect. Returns the window
  /// of cells whose cost may have changed (empty when the overlay did not change).
  CellWindow setOverlay(const CellWindow& window, const std::vector<uint8_t>& lethal);
  /// Removes every overlay obstacle. Returns the window of cells whose cost may have changed.
  CellWindow clearOverlay();
  size_t overlayCount() const { return overlay_count_; }

  /// Cells of reach of an obstacle: the inflation radius in cells (+1).
  int inflationCells() const;

private:
  static constexpr uint8_t kOccupiedBit = 1;
  static constexpr uint8_t kUnknownBit = 2;
  static constexpr uint8_t kOverlayBit = 4;
  static constexpr uint8_t kObstacleBit = 8;

  void updateFactors();
  void setFromCostmap(size_t i, unsigned char c, bool allow_unknown);
  void recompute(const CellWindow& inner);
  void refreshObstacleBit(size_t i);

  NavGrid base_;
  CostParams params_;
  std::vector<uint8_t> flags_;
  std::vector<uint8_t> cost_;
  std::vector<float> cell_factor_;
  size_t overlay_count_ = 0;
  double factor_[256] = {};
  double factor_unknown_[256] = {};
  // scratch of the distance transform
  std::vector<float> edt_f_, edt_d_, edt_z_, edt_col_;
  std::vector<int> edt_v_;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_COST_GRID_H
