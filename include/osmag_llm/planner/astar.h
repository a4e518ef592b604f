// A* on a CostGrid (ROS-free): 8-connected, octile heuristic, snapping of start and goal to the nearest traversable
// cell, optional restriction to a set of areas (used by the hierarchical planner) and optional line-of-sight
// shortcutting of the result.
//
// Moves: the 8 neighbours; a diagonal move needs both orthogonal neighbours traversable (no corner cutting).
// The cost of entering cell c over a step of length L (res or res*sqrt(2)) is L * CostGrid::factor(c).
#ifndef OSMAG_LLM_PLANNER_ASTAR_H
#define OSMAG_LLM_PLANNER_ASTAR_H

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "osmag_llm/planner/cost_grid.h"

namespace osmag
{
namespace nav
{

enum class PlanStatus
{
  kOk,
  kNoGrid,        ///< no grid yet / empty grid
  kStartInvalid,  ///< no traversable cell within snap_radius of the start
  kGoalInvalid,   ///< no traversable cell within snap_radius of the goal
  kNoPath,        ///< start and goal are not connected
  kOtherLevel,    ///< the goal is on another level and the robot cannot change level
  kBadRequest,    ///< unknown area / level, ...
};

const char* planStatusName(PlanStatus s);

/// Restricts a search to cells whose area label is allowed.
struct AreaFilter
{
  const std::vector<int32_t>* labels = nullptr;  ///< per cell: area index or -1 (see AreaLabels)
  std::vector<uint8_t> allowed;                  ///< per area index: 1 = the search may enter its cells
  bool allow_unlabelled = false;                 ///< cells with label -1
  bool admits(int index) const
  {
    const int32_t l = (*labels)[static_cast<size_t>(index)];
    return l < 0 ? allow_unlabelled : (static_cast<size_t>(l) < allowed.size() && allowed[static_cast<size_t>(l)]);
  }
};

/// An extra A* heuristic: an estimate (ideally a lower bound) of the cost from a cell to the goal; the search uses the
/// larger of it and the octile distance, computed once per cell and search. When it is not consistent, closed cells
/// are reopened only with PlanOptions::reopen (optimal for an admissible heuristic, but it can expand far more).
class CellHeuristic
{
public:
  virtual ~CellHeuristic() = default;
  virtual double estimate(int index, int x, int y) const = 0;
};

struct PlanOptions
{
  double snap_radius = 0.5;       ///< m: start / goal in a blocked cell move to the nearest traversable one within this
  bool shortcut = false;          ///< line-of-sight shortcutting of the grid path
  double shortcut_max_length = 0; ///< m: longest shortcut segment (0 = unlimited)
  double heuristic_weight = 1.0;  ///< > 1 trades optimality for speed (cost <= weight * optimal, consistent h)
  bool reopen = false;            ///< reopen closed cells reached cheaper (only with a CellHeuristic)
  size_t max_expansions = 0;      ///< 0 = unlimited
};

struct PlanResult
{
  PlanStatus status = PlanStatus::kNoGrid;
  std::string message;            ///< one line, empty when ok
  std::vector<Cell> cells;        ///< the grid path, start -> goal (every cell)
  std::vector<Vec2> points;       ///< the path in metres: cell centres, or the shortcut's vertices
  double cost = 0.0;              ///< sum of step costs of `cells` (m, weighted)
  double length = 0.0;            ///< metres along `points`
  double grid_length = 0.0;       ///< metres along `cells`
  size_t expanded = 0;            ///< cells taken off the open list
  double ms = 0.0;                ///< wall time of this call
  double shortcut_ms = 0.0;       ///< part of ms spent shortcutting
  Cell start, goal;               ///< after snapping
  double start_snap = 0.0;        ///< m moved by snapping
  double goal_snap = 0.0;
  bool ok() const { return status == PlanStatus::kOk; }
};

/// Length in metres of a polyline.
double polylineLength(const std::vector<Vec2>& pts);
/// The polyline with points added on every segment longer than `spacing` (evenly, so no gap exceeds it); the
/// original vertices are kept. spacing <= 0: unchanged.
std::vector<Vec2> densifyPolyline(const std::vector<Vec2>& pts, double spacing);

class AStar
{
public:
  AStar() = default;
  explicit AStar(const CostGrid* grid) : grid_(grid) {}
  void setGrid(const CostGrid* grid) { grid_ = grid; }
  const CostGrid* grid() const { return grid_; }

  /// Plans between two points in the grid frame (metres).
  PlanResult plan(const Vec2& start, const Vec2& goal, const PlanOptions& opt = PlanOptions(),
                  const AreaFilter* filter = nullptr, const CellHeuristic* heuristic = nullptr);
  /// Plans between two cells (no snapping; both must be traversable and admitted by the filter).
  PlanResult planCells(const Cell& start, const Cell& goal, const PlanOptions& opt = PlanOptions(),
                       const AreaFilter* filter = nullptr, const CellHeuristic* heuristic = nullptr);

  /// Nearest traversable cell (admitted by `filter` when given) to `p` within `radius` metres, by centre distance.
  /// False when there is none.
  bool snap(const Vec2& p, double radius, Cell* out, double* moved, const AreaFilter* filter = nullptr) const;

  /// True when the straight segment a -> b crosses no blocked cell (every cell it touches is traversable).
  bool lineTraversable(const Vec2& a, const Vec2& b) const;
  /// Weighted cost of the straight segment a -> b (sampled at res/4), infinity when it crosses a blocked cell.
  double lineCost(const Vec2& a, const Vec2& b) const;

  /// Line-of-sight shortcutting of a grid path: keeps a vertex only where the straight segment from the previous
  /// kept vertex would cross a blocked cell or cost more than the grid path it replaces.
  std::vector<Vec2> shortcut(const std::vector<Cell>& cells, double max_length = 0.0) const;

private:
  const CostGrid* grid_ = nullptr;
  // search state, reused across calls (stamped, never cleared)
  struct NodeState
  {
    double g;
    float h;         ///< the heuristic of the cell (computed once per search)
    uint32_t stamp;  ///< generation_: open, generation_ + 1: closed, else untouched in this search
    int32_t parent;
  };
  /// Search state per cell: zero-filled pages from calloc, so a large grid costs only the pages a search touches
  /// (a 12 M-cell grid's 290 MB are not written up front). Scratch: a copy starts empty.
  class StateBuffer
  {
  public:
    StateBuffer() = default;
    StateBuffer(const StateBuffer&) {}
    StateBuffer& operator=(const StateBuffer&) { return *this; }
    ~StateBuffer() { std::free(data_); }
    size_t size() const { return size_; }
    NodeState* data() { return data_; }
    /// n zeroed entries (stamp 0 = untouched); false when out of memory.
    bool reset(size_t n);

  private:
    NodeState* data_ = nullptr;
    size_t size_ = 0;
  };
  StateBuffer state_;
  uint32_t generation_ = 0;
  /// Open-list entry: key = f in 10 um steps (high bits) then -g in 0.25 mm steps (low 22 bits), so equal f are
  /// broken towards larger g exactly; a 4-ary min-heap of these.
  struct HeapEntry
  {
    uint64_t key;
    int32_t index;
  };
  void heapPush(const HeapEntry& e);
  HeapEntry heapPop();
  std::vector<HeapEntry> heap_;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_ASTAR_H
