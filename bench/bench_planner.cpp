// Planner benchmark: seeded random room pairs on every level of osmAG maps, the hierarchical planner (cold first plan
// and warm plans) against full-grid A* (path-cost ratio).
//
//   osmag_bench_planner [--resolution R] [--max-cells N] [--pairs K] [--seed S] [--robot-radius M] [--margin M]
//                       [--weight W] [--slack S] [--coarse R] [--allowance A] [--scale F] [--reopen] [--no-chain]
//                       [--chain-dijkstra N] [--level L] [--no-full]
//                       [--wall] [--shortcut] MAP.osm ...
//
// Per map and level: render (the project's rasterizer), CostGrid, HierarchicalPlanner set-up (area labels only: the
// door costs are computed per area when a plan first needs them). Then K distinct room pairs drawn with seed S (a
// point per room: pointInArea). The first plan of a fresh planner is the cold plan (it computes the areas it needs);
// every pair is then planned again warm. Pairs whose plan fails are dropped and counted. With full A* (default) each
// pair is also planned on the whole grid: worst and mean cost ratio hierarchical / full. Prints one table row per
// level; the resolution chosen (and why, when it differs from R) goes to stderr. Times are this thread's CPU time
// (robust on a shared machine); --wall: wall-clock. bench/run_bench_planner.sh runs it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <utility>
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
PlanOptions g_popt;   ///< --shortcut: line-of-sight shortcutting on (as OsmagGlobalPlanner's default)
bool g_wall = false;  ///< --wall: wall-clock ms; default: this thread's CPU ms (robust on a shared, loaded machine)
double nowMs()
{
  if (g_wall)
    return std::chrono::duration<double, std::milli>(Clock::now().time_since_epoch()).count();
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double percentile(std::vector<double> v, double p)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  return v[std::min(v.size() - 1, i)];
}

int usage()
{
  std::fprintf(stderr,
               "usage: osmag_bench_planner [--resolution R] [--max-cells N] [--pairs K] [--seed S] [--robot-radius M]\n"
               "                           [--margin M] [--weight W] [--slack S] [--coarse R] [--allowance A]\n"
               "                           [--scale F] [--reopen] [--no-chain] [--chain-dijkstra N]\n"
               "                           [--level L] [--no-full] [--wall] [--shortcut] MAP.osm ...\n");
  return 2;
}

bool number(const char* v, double* out)
{
  char* end = nullptr;
  *out = std::strtod(v, &end);
  return end != v && *end == '\0' && std::isfinite(*out);
}
}  // namespace

int main(int argc, char** argv)
{
  double res = 0.05, radius = 0.3, margin = 0.25, max_cells = 40e6, weight = 1.03, slack = 0.15, coarse = 0.2;
  double pairs_d = 100, seed_d = 1, allowance = -1, scale = -1;
  bool full = true, reopen = false, chain = true;
  double chain_dijkstra = -1;
  std::string only_level;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    double* target = nullptr;
    if (a == "--resolution")
      target = &res;
    else if (a == "--pairs")
      target = &pairs_d;
    else if (a == "--seed")
      target = &seed_d;
    else if (a == "--robot-radius")
      target = &radius;
    else if (a == "--margin")
      target = &margin;
    else if (a == "--max-cells")
      target = &max_cells;
    else if (a == "--weight")
      target = &weight;
    else if (a == "--slack")
      target = &slack;
    else if (a == "--coarse")
      target = &coarse;
    else if (a == "--allowance")
      target = &allowance;
    else if (a == "--scale")
      target = &scale;
    else if (a == "--no-full")
      full = false;
    else if (a == "--reopen")
      reopen = true;
    else if (a == "--no-chain")
      chain = false;
    else if (a == "--chain-dijkstra")
      target = &chain_dijkstra;
    else if (a == "--wall")
      g_wall = true;
    else if (a == "--shortcut")
      g_popt.shortcut = true;
    else if (a == "--level" && i + 1 < argc)
      only_level = argv[++i];
    else if (a == "-h" || a == "--help" || (!a.empty() && a[0] == '-'))
      return usage();
    else
      files.push_back(a);
    if (target)
    {
      if (i + 1 >= argc || !number(argv[i + 1], target))
      {
        std::fprintf(stderr, "osmag_bench_planner: %s needs a number\n", a.c_str());
        return 2;
      }
      ++i;
    }
  }
  if (files.empty())
    return usage();
  if (!(res > 0) || pairs_d < 1 || max_cells < 1 || weight < 1 || slack < 0 || chain_dijkstra > 1e9)
  {
    std::fprintf(stderr, "osmag_bench_planner: --resolution > 0, --pairs >= 1, --weight >= 1, --slack >= 0, "
                         "--chain-dijkstra <= 1e9\n");
    return 2;
  }
  const size_t pairs = static_cast<size_t>(pairs_d);
  std::printf("| map | level | rooms | grid (cells @ m) | render ms | cost ms | setup ms | pairs (dropped) | cold ms "
              "(areas: n, ms) | warm p50 / p95 / max ms | expanded p50 | full A* p50 ms | cost ratio mean / max | "
              "fallbacks "
              "| fields MB |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& file : files)
  {
    const double t0 = nowMs();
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
    const double load_ms = (nowMs() - t0);
    const RouteGraph graph = routeGraphFromMap(map);
    const std::string base = file.substr(file.rfind('/') == std::string::npos ? 0 : file.rfind('/') + 1);
    std::fprintf(stderr, "%s: loaded in %.1f ms, %zu areas, %zu doors\n", base.c_str(), load_ms, graph.areas.size(),
                 graph.doors.size());
    const osmag::Extent e = osmag::mapExtent(map);
    double r = res;
    while ((e.width() / r + 20) * (e.height() / r + 20) > max_cells)
      r += 0.05;
    if (r != res)
      std::fprintf(stderr, "%s: resolution %.2f m, not %.2f m: at %.2f m the %.0f x %.0f m extent passes --max-cells "
                   "%.0f\n", base.c_str(), r, res, res, e.width(), e.height(), max_cells);
    else
      std::fprintf(stderr, "%s: resolution %.2f m (as asked)\n", base.c_str(), r);
    for (const std::string& level : map.levels())
    {
      if (!only_level.empty() && level != only_level)
        continue;
      double tr = nowMs();
      const NavGrid grid = renderLevel(map, level, r);
      const double render_ms = (nowMs() - tr);
      CostParams cp;
      cp.robot_radius = radius;
      cp.inflation_margin = margin;
      double tc = nowMs();
      std::unique_ptr<CostGrid> cost;
      try
      {
        cost.reset(new CostGrid(grid, cp));
      }
      catch (const std::exception& ex)
      {
        std::fprintf(stderr, "osmag_bench_planner: %s\n", ex.what());
        return 2;
      }
      const double cost_ms = (nowMs() - tc);
      HierarchicalPlanner hp;
      hp.setCoarseResolution(coarse);
      hp.setLevel(&graph, level, cost.get());
      std::vector<Vec2> pts;
      for (size_t a = 0; a < graph.areas.size(); ++a)
      {
        const RouteArea& A = graph.areas[a];
        Vec2 p;
        if (!A.isStructure() && onLevel(A.levels, level) && hp.pointInArea(static_cast<int>(a), &p))
          pts.push_back(p);
      }
      std::vector<std::pair<size_t, size_t>> chosen;
      const size_t possible = pts.size() * (pts.size() > 0 ? pts.size() - 1 : 0) / 2;
      std::mt19937 rng(static_cast<unsigned>(seed_d));
      std::set<std::pair<size_t, size_t>> seen;
      while (chosen.size() < std::min(pairs, possible))
      {
        size_t i = rng() % pts.size(), j = rng() % pts.size();
        if (i == j)
          continue;
        if (i > j)
          std::swap(i, j);
        if (seen.insert(std::make_pair(i, j)).second)
          chosen.push_back(std::make_pair(i, j));
      }
      HierarchicalOptions hopt;
      hopt.heuristic_weight = weight;
      hopt.route_slack = slack;
      hopt.reopen = reopen;
      hopt.chain_fields = chain;
      if (chain_dijkstra >= 0)
        hopt.chain_dijkstra_cells = static_cast<size_t>(chain_dijkstra);
      if (allowance >= 0)
        hopt.field_allowance = allowance;
      if (scale >= 0)
        hopt.field_scale = scale;
      HierarchicalOptions off;
      off.enabled = false;
      std::vector<double> warm, expanded, full_ms, ratio;
      double cold_ms = 0.0, cold_areas_ms = 0.0;
      size_t cold_areas = 0;
      int fallbacks = 0, dropped = 0;
      for (size_t k = 0; k < chosen.size(); ++k)
      {
        const Vec2& s = pts[chosen[k].first];
        const Vec2& g = pts[chosen[k].second];
        if (k == 0)
        {
          const double tc0 = nowMs();
          const HierarchicalResult c = hp.plan(s, g, g_popt, hopt);
          cold_ms = nowMs() - tc0;
          cold_areas = c.areas_computed;
          cold_areas_ms = c.areas_ms;
        }
        const HierarchicalResult h = hp.plan(s, g, g_popt, hopt);
        if (!h.plan.ok())
        {
          ++dropped;
          std::fprintf(stderr, "%s level %s: pair %zu dropped: %s\n", base.c_str(), level.c_str(), k,
                       h.plan.message.c_str());
          continue;
        }
        // warm = nothing left to compute: the same pair planned again
        const double tw0 = nowMs();
        const HierarchicalResult w = hp.plan(s, g, g_popt, hopt);
        warm.push_back(nowMs() - tw0);
        expanded.push_back(static_cast<double>(w.expanded_total));
        fallbacks += w.mode == "fallback";
        if (getenv("OSMAG_BENCH_VERBOSE"))
          std::fprintf(stderr,
                       "pair %zu: %s %.2f ms, %zu expanded, %zu cells, areas %d -> %d, corridor %zu, %.2f,%.2f -> "
                       "%.2f,%.2f\n",
                       k, w.mode.c_str(), w.total_ms, w.expanded_total, w.plan.cells.size(), w.start_area, w.goal_area,
                       w.route.corridor.size(), s.x, s.y, g.x, g.y);
        if (full)
        {
          const double tf0 = nowMs();
          const HierarchicalResult f = hp.plan(s, g, PlanOptions(), off);
          const double f_ms = nowMs() - tf0;
          if (f.plan.ok())
          {
            full_ms.push_back(f_ms);
            ratio.push_back(w.plan.cost / f.plan.cost);
            if (getenv("OSMAG_BENCH_VERBOSE") && ratio.back() > 1.02)
            {
              std::fprintf(stderr, "pair %zu: ratio %.4f, route", k, ratio.back());
              for (int a : w.route.areas)
                std::fprintf(stderr, " %d", a);
              std::fprintf(stderr, "; full path areas:");
              int last = -2;
              for (const Cell& c : f.plan.cells)
              {
                const int l = hp.labels().at(cost->geometry().index(c));
                if (l != last)
                  std::fprintf(stderr, " %d", l);
                last = l;
              }
              std::fprintf(stderr, "\n");
            }
          }
        }
        if ((k + 1) % 25 == 0)
          std::fprintf(stderr, "%s level %s: %zu / %zu pairs\n", base.c_str(), level.c_str(), k + 1, chosen.size());
      }
      double rmean = 0.0;
      for (double x : ratio)
        rmean += x / ratio.size();
      std::printf("| %s | %s | %zu | %dx%d @ %.2f | %.1f | %.1f | %.1f | %zu (%d) | %.1f (%zu, %.1f) | "
                  "%.2f / %.2f / %.2f | %.0f | %s | %s | %d | %.1f |\n",
                  base.c_str(), level.c_str(), pts.size(), grid.geometry.width, grid.geometry.height, r, render_ms,
                  cost_ms, hp.setupMs(), chosen.size(), dropped, cold_ms, cold_areas, cold_areas_ms,
                  percentile(warm, 0.5), percentile(warm, 0.95), percentile(warm, 1.0), percentile(expanded, 0.5),
                  full ? std::to_string(percentile(full_ms, 0.5)).substr(0, 7).c_str() : "-",
                  full ? (std::to_string(rmean).substr(0, 6) + " / " +
                          std::to_string(percentile(ratio, 1.0)).substr(0, 6)).c_str() : "-",
                  fallbacks, hp.doorFields().bytes() / 1e6);
      std::fflush(stdout);
    }
  }
  return 0;
}
