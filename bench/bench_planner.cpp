// Planner benchmark: far room-to-room plans on every level of osmAG maps, full A* vs hierarchical (+ shortcut).
//
//   osmag_bench_planner [--resolution R] [--pairs K] [--robot-radius M] [--margin M] MAP.osm [MAP.osm ...]
//
// Per map and level: render (the project's rasterizer), CostGrid, HierarchicalPlanner set-up (area labels + in-area
// door costs); then the K room pairs farthest apart (straight line between points of the rooms), each planned with
// full-grid A* and with the hierarchical planner, with and without line-of-sight shortcutting. Prints ms (mean /
// median / max), cells expanded and the hierarchical / full ratios of cost and length. bench/run_bench_planner.sh
// runs it on the demo map, the shared maps and a synthetic 150-area map.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"
#include "osmag_llm/planner/hierarchical_planner.h"
#include "osmag_llm/planner/map_adapter.h"
#include "osmag_llm/rasterizer.h"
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

struct Series
{
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double mean() const
  {
    double s = 0;
    for (double x : v)
      s += x;
    return v.empty() ? 0.0 : s / v.size();
  }
  double median() const
  {
    if (v.empty())
      return 0.0;
    std::vector<double> w(v);
    std::sort(w.begin(), w.end());
    return w[w.size() / 2];
  }
  double max() const { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
};

int usage()
{
  std::fprintf(stderr,
               "usage: osmag_bench_planner [--resolution R] [--pairs K] [--robot-radius M] [--margin M] MAP.osm ...\n");
  return 2;
}
}  // namespace

int main(int argc, char** argv)
{
  double res = 0.05, radius = 0.3, margin = 0.25;
  size_t pairs = 20;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (a == "--resolution" || a == "--pairs" || a == "--robot-radius" || a == "--margin")
    {
      const char* v = next();
      if (!v)
        return usage();
      if (a == "--resolution")
        res = std::atof(v);
      else if (a == "--pairs")
        pairs = static_cast<size_t>(std::atoi(v));
      else if (a == "--robot-radius")
        radius = std::atof(v);
      else
        margin = std::atof(v);
    }
    else if (a == "-h" || a == "--help")
    {
      return usage();
    }
    else
    {
      files.push_back(a);
    }
  }
  if (files.empty())
    return usage();
  std::printf("| map | level | rooms | grid (cells @ m) | render ms | cost ms | setup ms | pairs | full ms mean / median / max "
              "| hier ms mean / median / max | hier+shortcut ms mean | expanded full / hier | cost ratio max | "
              "length ratio max | fallbacks |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& file : files)
  {
    const auto t0 = Clock::now();
    osmag::Map map;
    try
    {
      map = osmag::loadMap(file);
    }
    catch (const std::exception& e)
    {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
    const double load_ms = msSince(t0);
    const RouteGraph graph = routeGraphFromMap(map);
    std::string base = file.substr(file.rfind('/') == std::string::npos ? 0 : file.rfind('/') + 1);
    std::fprintf(stderr, "%s: loaded in %.1f ms, %zu areas, %zu doors\n", base.c_str(), load_ms, graph.areas.size(),
                 graph.doors.size());
    const double r = resolutionFor(map, res);
    if (r != res)
      std::fprintf(stderr, "%s: %.2f m cells (%.2f m would pass 6 M cells)\n", base.c_str(), r, res);
    for (const std::string& level : map.levels())
    {
      auto tr = Clock::now();
      const NavGrid grid = renderLevel(map, level, r);
      const double render_ms = msSince(tr);
      CostParams cp;
      cp.robot_radius = radius;
      cp.inflation_margin = margin;
      auto tc = Clock::now();
      std::unique_ptr<CostGrid> cost(new CostGrid(grid, cp));
      const double cost_ms = msSince(tc);
      HierarchicalPlanner hp;
      hp.setLevel(&graph, level, cost.get());
      // rooms and a point in each
      std::vector<Vec2> pts;
      for (size_t a = 0; a < graph.areas.size(); ++a)
      {
        const RouteArea& A = graph.areas[a];
        Vec2 p;
        if (!A.isStructure() && onLevel(A.levels, level) && hp.pointInArea(static_cast<int>(a), &p))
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
      Series full_ms, hier_ms, sc_ms;
      size_t exp_full = 0, exp_hier = 0;
      double worst_cost = 0.0, worst_len = 0.0;
      int fallbacks = 0, n = 0;
      HierarchicalOptions off;
      off.enabled = false;
      PlanOptions sc;
      sc.shortcut = true;
      for (const Pair& p : all)
      {
        const HierarchicalResult f = hp.plan(pts[p.i], pts[p.j], PlanOptions(), off);
        const HierarchicalResult h = hp.plan(pts[p.i], pts[p.j]);
        const HierarchicalResult s = hp.plan(pts[p.i], pts[p.j], sc);
        if (!f.plan.ok() || !h.plan.ok())
          continue;
        ++n;
        full_ms.add(f.total_ms);
        hier_ms.add(h.total_ms);
        sc_ms.add(s.total_ms);
        exp_full += f.expanded_total;
        exp_hier += h.expanded_total;
        worst_cost = std::max(worst_cost, h.plan.cost / f.plan.cost);
        worst_len = std::max(worst_len, h.plan.grid_length / f.plan.grid_length);
        fallbacks += h.mode == "fallback";
      }
      std::printf("| %s | %s | %zu | %dx%d @ %.2f | %.1f | %.1f | %.1f | %d | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f | %.2f | "
                  "%zu / %zu | %.4f | %.4f | %d |\n",
                  base.c_str(), level.c_str(), pts.size(), grid.geometry.width, grid.geometry.height, r, render_ms, cost_ms,
                  hp.setupMs(), n, full_ms.mean(), full_ms.median(), full_ms.max(), hier_ms.mean(), hier_ms.median(),
                  hier_ms.max(), sc_ms.mean(), n ? exp_full / n : 0, n ? exp_hier / n : 0, worst_cost, worst_len,
                  fallbacks);
      std::fflush(stdout);
    }
  }
  return 0;
}
