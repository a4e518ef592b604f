// gtest of the grid planner core: A* against a brute-force shortest path, inflation, failures, snapping, unknown
// space, shortcutting and the incremental overlay update of CostGrid.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "osmag_llm/planner/astar.h"
#include "osmag_llm/planner/cost_grid.h"

using namespace osmag::nav;

namespace
{
// Bellman-Ford style relaxation until nothing changes: slow, obviously right.
std::vector<double> bruteForceCosts(const CostGrid& cg, const Cell& start)
{
  const GridGeometry& g = cg.geometry();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(g.size(), inf);
  d[static_cast<size_t>(g.index(start))] = 0.0;
  bool changed = true;
  while (changed)
  {
    changed = false;
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x)
      {
        const int i = g.index(x, y);
        if (!std::isfinite(d[static_cast<size_t>(i)]))
          continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
          {
            if (!dx && !dy)
              continue;
            const int nx = x + dx, ny = y + dy;
            if (!g.contains(nx, ny) || cg.blocked(g.index(nx, ny)))
              continue;
            if (dx && dy && (cg.blocked(g.index(nx, y)) || cg.blocked(g.index(x, ny))))
              continue;
            const double step = (dx && dy) ? g.resolution * std::sqrt(2.0) : g.resolution;
            const double nd = d[static_cast<size_t>(i)] + step * cg.factor(g.index(nx, ny));
            if (nd < d[static_cast<size_t>(g.index(nx, ny))] - 1e-12)
            {
              d[static_cast<size_t>(g.index(nx, ny))] = nd;
              changed = true;
            }
          }
      }
  }
  return d;
}

NavGrid randomGrid(std::mt19937& rng, int w, int h)
{
  NavGrid grid(w, h, 0.05, -0.3, 0.7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double density = 0.05 + 0.1 * u(rng);
  for (auto& v : grid.data)
  {
    const double r = u(rng);
    v = r < density ? kOccupiedCell : (r < density + 0.03 ? kUnknownCell : kFreeCell);
  }
  // a few wall segments
  std::uniform_int_distribution<int> ux(0, w - 1), uy(0, h - 1);
  for (int k = 0; k < 4; ++k)
  {
    const int x = ux(rng), y = uy(rng), len = 5 + ux(rng) / 2;
    const bool horizontal = u(rng) < 0.5;
    for (int i = 0; i < len; ++i)
    {
      const int cx = horizontal ? x + i : x, cy = horizontal ? y : y + i;
      if (grid.geometry.contains(cx, cy))
        grid.at(cx, cy) = kOccupiedCell;
    }
  }
  return grid;
}

// Every step is to one of the 8 neighbours, no cell is blocked, no corner is cut.
void expectValidPath(const CostGrid& cg, const PlanResult& r)
{
  const GridGeometry& g = cg.geometry();
  ASSERT_FALSE(r.cells.empty());
  EXPECT_EQ(r.start, r.cells.front());
  EXPECT_EQ(r.goal, r.cells.back());
  double cost = 0.0;
  for (size_t i = 0; i < r.cells.size(); ++i)
  {
    ASSERT_FALSE(cg.blocked(r.cells[i]));
    if (i == 0)
      continue;
    const int dx = r.cells[i].x - r.cells[i - 1].x, dy = r.cells[i].y - r.cells[i - 1].y;
    ASSERT_LE(std::abs(dx), 1);
    ASSERT_LE(std::abs(dy), 1);
    ASSERT_TRUE(dx || dy);
    if (dx && dy)
    {
      EXPECT_FALSE(cg.blocked(Cell(r.cells[i - 1].x + dx, r.cells[i - 1].y)));
      EXPECT_FALSE(cg.blocked(Cell(r.cells[i - 1].x, r.cells[i - 1].y + dy)));
    }
    cost += ((dx && dy) ? g.resolution * std::sqrt(2.0) : g.resolution) * cg.factor(g.index(r.cells[i]));
  }
  EXPECT_NEAR(cost, r.cost, 1e-6 * (1.0 + cost));
}

// A corridor world: two 3 m x 3 m rooms joined by a 2 m wide, 4 m long corridor, walls 0.1 m.
NavGrid corridorWorld()
{
  NavGrid grid(220, 80, 0.05, 0.0, 0.0, kOccupiedCell);
  grid.fillBox(0.1, 0.1, 3.0, 3.9, kFreeCell);    // room A
  grid.fillBox(3.0, 1.0, 8.0, 3.0, kFreeCell);    // corridor, 2 m wide (y 1..3)
  grid.fillBox(8.0, 0.1, 10.9, 3.9, kFreeCell);   // room B
  return grid;
}
}  // namespace

TEST(AStar, MatchesBruteForceOnRandomGrids)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0, unreachable = 0;
  for (int trial = 0; trial < 60; ++trial)
  {
    const int w = 20 + static_cast<int>(u(rng) * 30), h = 15 + static_cast<int>(u(rng) * 25);
    const NavGrid grid = randomGrid(rng, w, h);
    CostParams p;
    p.robot_radius = (trial % 3 == 0) ? 0.0 : 0.05 * (trial % 3);
    p.inflation_margin = 0.05 + 0.1 * u(rng);
    p.cost_scale = 5.0 * u(rng);
    p.unknown = (trial % 4 == 0) ? UnknownPolicy::kPenalty : (trial % 4 == 1 ? UnknownPolicy::kFree
                                                                             : UnknownPolicy::kLethal);
    const CostGrid cg(grid, p);
    std::vector<int> free_cells;
    for (int i = 0; i < static_cast<int>(grid.geometry.size()); ++i)
      if (!cg.blocked(i))
        free_cells.push_back(i);
    if (free_cells.size() < 2)
      continue;
    std::uniform_int_distribution<size_t> pick(0, free_cells.size() - 1);
    AStar astar(&cg);
    for (int q = 0; q < 5; ++q)
    {
      const Cell s = grid.geometry.cellOf(free_cells[pick(rng)]), e = grid.geometry.cellOf(free_cells[pick(rng)]);
      const std::vector<double> d = bruteForceCosts(cg, s);
      const double want = d[static_cast<size_t>(grid.geometry.index(e))];
      const PlanResult r = astar.planCells(s, e);
      if (!std::isfinite(want))
      {
        EXPECT_EQ(PlanStatus::kNoPath, r.status);
        ++unreachable;
        continue;
      }
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_NEAR(want, r.cost, 1e-4 * (1.0 + want)) << "trial " << trial;
      expectValidPath(cg, r);
      ++compared;
    }
  }
  EXPECT_GT(compared, 150);
  EXPECT_GT(unreachable, 5);
}

TEST(AStar, InflationKeepsClearance)
{
  const NavGrid grid = corridorWorld();
  CostParams p;
  p.robot_radius = 0.3;
  p.inflation_margin = 0.4;
  p.cost_scale = 3.0;
  const CostGrid cg(grid, p);
  AStar astar(&cg);
  const PlanResult r = astar.plan(Vec2(1.0, 3.4), Vec2(10.0, 0.6));
  ASSERT_TRUE(r.ok()) << r.message;
  const GridGeometry& g = grid.geometry;
  double min_clear = 1e9, min_clear_corridor = 1e9;
  for (const Cell& c : r.cells)
  {
    const Vec2 pc = g.cellCentre(c);
    double best = 1e9;
    for (int i = 0; i < static_cast<int>(g.size()); ++i)
      if (grid.data[static_cast<size_t>(i)] == kOccupiedCell)
        best = std::min(best, distance(pc, g.cellCentre(i)));
    min_clear = std::min(min_clear, best);
    if (pc.x > 4.0 && pc.x < 7.0)
      min_clear_corridor = std::min(min_clear_corridor, best);
  }
  EXPECT_GE(min_clear, p.robot_radius - 1e-9);
  // in the 2 m corridor there is room for the full margin: the path keeps it (up to a cell)
  EXPECT_GE(min_clear_corridor, p.robot_radius + p.inflation_margin - g.resolution);
  // without cost the path hugs the inscribed boundary
  CostParams p0 = p;
  p0.cost_scale = 0.0;
  const CostGrid cg0(grid, p0);
  AStar a0(&cg0);
  const PlanResult r0 = a0.plan(Vec2(1.0, 3.4), Vec2(10.0, 0.6));
  ASSERT_TRUE(r0.ok());
  EXPECT_LE(r0.grid_length, r.grid_length + 1e-9);
}

TEST(AStar, UnreachableGivesClearFailure)
{
  NavGrid grid = corridorWorld();
  grid.fillBox(5.0, 0.0, 5.3, 4.0, kOccupiedCell);  // wall across the corridor
  CostParams p;
  const CostGrid cg(grid, p);
  AStar astar(&cg);
  const PlanResult r = astar.plan(Vec2(1.0, 2.0), Vec2(10.0, 2.0));
  EXPECT_EQ(PlanStatus::kNoPath, r.status);
  EXPECT_NE(std::string::npos, r.message.find("not connected")) << r.message;
  EXPECT_GT(r.expanded, 100u);
  EXPECT_TRUE(r.cells.empty());

  // a goal deep inside the wall, farther than snap_radius from free space
  PlanOptions opt;
  opt.snap_radius = 0.2;
  const PlanResult rg = astar.plan(Vec2(1.0, 2.0), Vec2(5.15, 2.0), opt);
  EXPECT_EQ(PlanStatus::kGoalInvalid, rg.status);
  EXPECT_NE(std::string::npos, rg.message.find("snap_radius 0.20")) << rg.message;
  // a start outside the grid
  const PlanResult rs = astar.plan(Vec2(-5.0, 2.0), Vec2(1.0, 2.0), opt);
  EXPECT_EQ(PlanStatus::kStartInvalid, rs.status);
  EXPECT_NE(std::string::npos, rs.message.find("outside the grid")) << rs.message;
  // no grid
  AStar none;
  EXPECT_EQ(PlanStatus::kNoGrid, none.plan(Vec2(0, 0), Vec2(1, 1)).status);
}

TEST(AStar, SnapsStartAndGoalToNearestFreeCell)
{
  const NavGrid grid = corridorWorld();
  CostParams p;
  p.robot_radius = 0.3;
  const CostGrid cg(grid, p);
  AStar astar(&cg);
  PlanOptions opt;
  opt.snap_radius = 0.6;
  // goal 0.1 m from the wall of room B: inside the inscribed radius -> snapped ~0.2 m inward
  const PlanResult r = astar.plan(Vec2(1.5, 2.0), Vec2(10.8, 2.0), opt);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.goal_snap, 0.1);
  EXPECT_LE(r.goal_snap, 0.6);
  EXPECT_EQ(0.0, r.start_snap);
  EXPECT_FALSE(cg.blocked(r.goal));
}

TEST(AStar, UnknownSpacePolicy)
{
  // a free room whose direct way is through an unknown strip; the known way goes around
  NavGrid grid(120, 60, 0.05, 0.0, 0.0, kFreeCell);
  grid.fillBox(2.9, 0.0, 3.1, 2.5, kUnknownCell);
  const Vec2 s(1.0, 1.0), e(5.0, 1.0);
  CostParams p;
  p.robot_radius = 0.1;
  p.inflation_margin = 0.0;
  double len[3];
  const UnknownPolicy pols[3] = {UnknownPolicy::kLethal, UnknownPolicy::kPenalty, UnknownPolicy::kFree};
  for (int k = 0; k < 3; ++k)
  {
    p.unknown = pols[k];
    p.unknown_penalty = 1.0;
    const CostGrid cg(grid, p);
    AStar astar(&cg);
    const PlanResult r = astar.plan(s, e);
    ASSERT_TRUE(r.ok()) << r.message;
    len[k] = r.grid_length;
    bool through_unknown = false;
    for (const Cell& c : r.cells)
      through_unknown |= cg.unknown(grid.geometry.index(c));
    EXPECT_EQ(pols[k] != UnknownPolicy::kLethal, through_unknown) << unknownPolicyName(pols[k]);
  }
  EXPECT_GT(len[0], len[2] + 1.0);  // lethal: around the strip
  EXPECT_NEAR(len[1], len[2], 0.1);  // a 0.2 m strip at penalty 1 is still worth crossing
  UnknownPolicy parsed;
  EXPECT_TRUE(parseUnknownPolicy("penalty", &parsed));
  EXPECT_EQ(UnknownPolicy::kPenalty, parsed);
  EXPECT_FALSE(parseUnknownPolicy("maybe", &parsed));
}

TEST(AStar, ShortcutIsShorterTraversableAndNoCostlier)
{
  const NavGrid grid = corridorWorld();
  CostParams p;
  p.robot_radius = 0.3;
  p.inflation_margin = 0.3;
  const CostGrid cg(grid, p);
  AStar astar(&cg);
  PlanOptions opt;
  opt.shortcut = true;
  const PlanResult r = astar.plan(Vec2(0.7, 3.3), Vec2(10.3, 0.7), opt);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.points.size(), r.cells.size() / 5);
  EXPECT_LT(r.length, r.grid_length);
  double cont = 0.0;
  for (size_t i = 1; i < r.points.size(); ++i)
  {
    EXPECT_TRUE(astar.lineTraversable(r.points[i - 1], r.points[i]));
    cont += astar.lineCost(r.points[i - 1], r.points[i]);
  }
  EXPECT_LE(cont, r.cost * 1.02);
  EXPECT_EQ(grid.geometry.cellCentre(r.cells.front()).x, r.points.front().x);
  EXPECT_EQ(grid.geometry.cellCentre(r.cells.back()).y, r.points.back().y);
}

TEST(AStar, LineTraversalSeesCornerCells)
{
  NavGrid grid(10, 10, 1.0, 0.0, 0.0, kFreeCell);
  grid.at(3, 2) = kOccupiedCell;  // touches the diagonal through (3,3) only at a corner
  CostParams p;
  p.robot_radius = 0.0;
  p.inflation_margin = 0.0;
  const CostGrid cg(grid, p);
  AStar astar(&cg);
  EXPECT_FALSE(astar.lineTraversable(Vec2(2.5, 2.5), Vec2(3.5, 3.5)));  // through the corner (3, 3)
  EXPECT_FALSE(astar.lineTraversable(Vec2(0.5, 0.5), Vec2(6.5, 6.5)));
  EXPECT_TRUE(astar.lineTraversable(Vec2(0.5, 1.5), Vec2(6.5, 7.5)));   // parallel, one cell off
  EXPECT_TRUE(astar.lineTraversable(Vec2(0.5, 5.5), Vec2(9.5, 5.5)));
  EXPECT_FALSE(astar.lineTraversable(Vec2(0.5, 2.5), Vec2(9.5, 2.5)));
}

TEST(CostGrid, OverlayWindowUpdateEqualsFullRecompute)
{
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> ux(0, 79), uy(0, 59), us(1, 12);
  NavGrid grid(80, 60, 0.05, 1.0, -2.0, kFreeCell);
  grid.fillBox(1.0, -2.0, 5.0, -1.9, kOccupiedCell);
  grid.fillBox(2.0, -1.0, 2.2, 0.5, kOccupiedCell);
  CostParams p;
  p.robot_radius = 0.2;
  p.inflation_margin = 0.3;
  CostGrid inc(grid, p);
  std::vector<uint8_t> overlay(grid.geometry.size(), 0);
  for (int step = 0; step < 40; ++step)
  {
    const int x0 = ux(rng), y0 = uy(rng);
    const CellWindow w(x0, y0, x0 + us(rng), y0 + us(rng));
    std::vector<uint8_t> patch(static_cast<size_t>(w.width()) * static_cast<size_t>(w.height()));
    for (auto& v : patch)
      v = (rng() % 5 == 0) ? 1 : 0;
    inc.setOverlay(w, patch);
    for (int y = w.y0; y <= w.y1; ++y)
      for (int x = w.x0; x <= w.x1; ++x)
        if (grid.geometry.contains(x, y))
          overlay[static_cast<size_t>(grid.geometry.index(x, y))] =
              patch[static_cast<size_t>((y - w.y0) * w.width() + (x - w.x0))];
    if (step == 25)
    {
      inc.clearOverlay();
      std::fill(overlay.begin(), overlay.end(), 0);
    }
    NavGrid baked = grid;
    size_t count = 0;
    for (size_t i = 0; i < overlay.size(); ++i)
      if (overlay[i])
      {
        baked.data[i] = kOccupiedCell;
        ++count;
      }
    const CostGrid full(baked, p);
    size_t diff = 0;
    for (int i = 0; i < static_cast<int>(grid.geometry.size()); ++i)
      diff += inc.cost(i) != full.cost(i);
    ASSERT_EQ(0u, diff) << "step " << step;
    // cells occupied in the base grid and in the overlay count once in the overlay
    EXPECT_EQ(count, inc.overlayCount());
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
