// The osmag planners against navfn and global_planner (ros-planning/navigation) on the same grid and pairs.
//
//   osmag_bench_planner_navfn [--resolution R] [--pairs K] MAP.osm [MAP.osm ...]
//
// Built only when navfn and global_planner are found (cmake/navigation.cmake). Per level: the rendered grid,
// inflated by our CostGrid (robot 0.30 m + margin 0.25 m), converted to costmap_2d values (blocked -> 254, cost
// level c -> 1 + 251 c / 254); then the K room pairs farthest apart, each planned with
//   navfn Dijkstra   NavFn::setCostmap + calcNavFnDijkstra(true) + calcPath (what NavfnROS::makePlan runs),
//   navfn A*         the same with calcNavFnAstar,
//   global_planner   DijkstraExpansion + QuadraticCalculator + GradientPath (its defaults) and
//                    AStarExpansion + GridPath,
//   osmag            full A* and hierarchical (as bench_planner),
// printing the mean ms and path length of each (the navigation planners' times include their per-plan map copy, as
// in move_base).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <global_planner/astar.h>
#include <global_planner/dijkstra.h>
#include <global_planner/gradient_path.h>
#include <global_planner/grid_path.h>
#include <global_planner/quadratic_calculator.h>
#include <navfn/navfn.h>

#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"
#include "osmag_llm/planner/hierarchical_planner.h"
#include "osmag_llm/planner/map_adapter.h"
#include "osmag_llm/render/render_map.h"

using namespace osmag::nav;
using Clock = std::chrono::steady_clock;

namespace
{
/// `res`, or the next multiple of 0.05 m that keeps the grid under ~6 M cells (cad_small.osm is not to scale).
double resolutionFor(const osmag::Map& map, double res)
{
  const osmag::Extent e = osmag::mapExtent(map);
  while ((e.width() / res + 20) * (e.height() / res + 20) > 6e6)
    res += 0.05;
  return res;
}

double msSince(Clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Acc
{
  double ms = 0.0, len = 0.0;
  int n = 0, fails = 0;
  void add(double m, double l)
  {
    ms += m;
    len += l;
    ++n;
  }
};

double polyLen(const std::vector<std::pair<float, float>>& p, double res)
{
  double l = 0.0;
  for (size_t i = 1; i < p.size(); ++i)
    l += std::hypot(p[i].first - p[i - 1].first, p[i].second - p[i - 1].second);
  return l * res;
}
}  // namespace

int main(int argc, char** argv)
{
  double res = 0.05;
  size_t pairs = 10;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if ((a == "--resolution" || a == "--pairs") && i + 1 < argc)
    {
      if (a == "--resolution")
        res = std::atof(argv[++i]);
      else
        pairs = static_cast<size_t>(std::atoi(argv[++i]));
    }
    else
      files.push_back(a);
  }
  if (files.empty())
  {
    std::fprintf(stderr, "usage: osmag_bench_planner_navfn [--resolution R] [--pairs K] MAP.osm ...\n");
    return 2;
  }
  std::printf("| map | level | pairs | navfn Dijkstra ms / m | navfn A* ms / m | global_planner Dijkstra ms / m | "
              "global_planner A* ms / m | osmag full A* ms / m | osmag hierarchical ms / m |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& file : files)
  {
    const osmag::Map map = osmag::loadMap(file);
    const RouteGraph graph = routeGraphFromMap(map);
    const std::string base = file.substr(file.rfind('/') == std::string::npos ? 0 : file.rfind('/') + 1);
    const double r = resolutionFor(map, res);
    for (const std::string& level : map.levels())
    {
      const NavGrid grid = renderLevel(map, level, r);
      CostParams cp;
      std::unique_ptr<CostGrid> cost(new CostGrid(grid, cp));
      HierarchicalPlanner hp;
      hp.setLevel(&graph, level, cost.get());
      const GridGeometry& g = grid.geometry;
      const int nx = g.width, ny = g.height;
      std::vector<unsigned char> cm(g.size());
      for (size_t i = 0; i < g.size(); ++i)
      {
        const uint8_t c = cost->cost(static_cast<int>(i));
        cm[i] = c == CostGrid::kBlocked ? 254 : static_cast<unsigned char>(1 + (251 * c) / 254);
      }
      std::vector<Vec2> pts;
      for (size_t a = 0; a < graph.areas.size(); ++a)
      {
        Vec2 p;
        if (!graph.areas[a].isStructure() && onLevel(graph.areas[a].levels, level) &&
            hp.pointInArea(static_cast<int>(a), &p))
          pts.push_back(p);
      }
      struct Pair
      {
        double d;
        size_t i, j;
      };
      std::vector<Pair> all;
      for (size_t i = 0; i < pts.size(); ++i)
        for (size_t j = i + 1; j < pts.size(); ++j)
          all.push_back(Pair{distance(pts[i], pts[j]), i, j});
      std::sort(all.begin(), all.end(), [](const Pair& a, const Pair& b) { return a.d > b.d; });
      if (all.size() > pairs)
        all.resize(pairs);

      navfn::NavFn nav(nx, ny);
      global_planner::QuadraticCalculator qcalc(nx, ny);
      global_planner::PotentialCalculator pcalc(nx, ny);
      global_planner::DijkstraExpansion dij(&qcalc, nx, ny);
      global_planner::AStarExpansion ast(&pcalc, nx, ny);
      // as GlobalPlanner::makePlan: setSize after construction (the base constructor's call is not virtual)
      qcalc.setSize(nx, ny);
      pcalc.setSize(nx, ny);
      dij.setSize(nx, ny);
      ast.setSize(nx, ny);
      dij.setHasUnknown(false);
      ast.setHasUnknown(false);
      global_planner::GradientPath gpath(&qcalc);
      global_planner::GridPath grpath(&pcalc);
      gpath.setSize(nx, ny);
      grpath.setSize(nx, ny);
      std::vector<float> potential(g.size());
      std::vector<unsigned char> work(cm);
      Acc nd, na, gd, ga, of, oh;
      HierarchicalOptions off;
      off.enabled = false;
      for (const Pair& p : all)
      {
        const Cell s = g.worldToCell(pts[p.i]), e = g.worldToCell(pts[p.j]);
        // navfn plans from the goal back to the start (as NavfnROS)
        for (int mode = 0; mode < 2; ++mode)
        {
          const auto t0 = Clock::now();
          nav.setCostmap(cm.data(), true, false);
          int start[2] = {e.x, e.y}, goal[2] = {s.x, s.y};
          nav.setStart(start);
          nav.setGoal(goal);
          const bool ok = mode == 0 ? nav.calcNavFnDijkstra(true) : nav.calcNavFnAstar();
          const int len = ok ? nav.calcPath(nx * ny / 2) : 0;
          const double ms = msSince(t0);
          double l = 0.0;
          for (int k = 1; k < len; ++k)
            l += std::hypot(nav.getPathX()[k] - nav.getPathX()[k - 1], nav.getPathY()[k] - nav.getPathY()[k - 1]);
          Acc& acc = mode == 0 ? nd : na;
          if (ok && len > 0)
            acc.add(ms, l * r);
          else
            ++acc.fails;
        }
        for (int mode = 0; mode < 2; ++mode)
        {
          std::copy(cm.begin(), cm.end(), work.begin());  // the costmap copy move_base hands the planner
          const auto t0 = Clock::now();
          std::vector<std::pair<float, float>> path;
          global_planner::Expander& ex = mode == 0 ? static_cast<global_planner::Expander&>(dij)
                                                   : static_cast<global_planner::Expander&>(ast);
          global_planner::Traceback& tb = mode == 0 ? static_cast<global_planner::Traceback&>(gpath)
                                                    : static_cast<global_planner::Traceback&>(grpath);
          bool ok = ex.calculatePotentials(work.data(), s.x, s.y, e.x, e.y, nx * ny * 2, potential.data());
          if (ok)
          {
            ex.clearEndpoint(work.data(), potential.data(), e.x, e.y, 2);
            ok = tb.getPath(potential.data(), s.x, s.y, e.x, e.y, path);
          }
          const double ms = msSince(t0);
          Acc& acc = mode == 0 ? gd : ga;
          if (ok)
            acc.add(ms, polyLen(path, r));
          else
            ++acc.fails;
        }
        const HierarchicalResult f = hp.plan(pts[p.i], pts[p.j], PlanOptions(), off);
        const HierarchicalResult h = hp.plan(pts[p.i], pts[p.j]);
        if (f.plan.ok())
          of.add(f.total_ms, f.plan.length);
        else
          ++of.fails;
        if (h.plan.ok())
          oh.add(h.total_ms, h.plan.length);
        else
          ++oh.fails;
      }
      auto cell = [](const Acc& a) {
        char buf[64];
        if (a.n == 0)
          std::snprintf(buf, sizeof(buf), "- (%d failed)", a.fails);
        else if (a.fails)
          std::snprintf(buf, sizeof(buf), "%.1f / %.1f (%d failed)", a.ms / a.n, a.len / a.n, a.fails);
        else
          std::snprintf(buf, sizeof(buf), "%.1f / %.1f", a.ms / a.n, a.len / a.n);
        return std::string(buf);
      };
      std::printf("| %s | %s | %zu | %s | %s | %s | %s | %s | %s |\n", base.c_str(), level.c_str(), all.size(),
                  cell(nd).c_str(), cell(na).c_str(), cell(gd).c_str(), cell(ga).c_str(), cell(of).c_str(),
                  cell(oh).c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
