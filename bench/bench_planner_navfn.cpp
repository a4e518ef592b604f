// osmag_llm/OsmagGlobalPlanner against navfn/NavfnROS and global_planner/GlobalPlanner (ros-planning/navigation),
// each through its nav_core makePlan() on the same costmap_2d::Costmap2D and the same seeded room pairs.
//
//   osmag_bench_planner_navfn [--resolution R] [--pairs K] [--seed S] [--max-cells N] MAP.osm [MAP.osm ...]
//
// Needs a ROS master (the planners read parameters): bench/run_bench_planner.sh starts one. Built only when navfn
// and global_planner are found (cmake/navigation.cmake). Per level: the rendered grid inflated by our CostGrid (robot
// 0.30 m + margin 0.25 m) written into a Costmap2D as costmap_2d values (blocked 254, cost level c -> 1 + 251 c /
// 254); the planners, configured as launch/move_base_osmag.launch does:
//   navfn           NavfnROS, defaults (allow_unknown false)
//   global_planner  GlobalPlanner, use_dijkstra false (A*), use_grid_path true, allow_unknown false
//   osmag           OsmagGlobalPlanner with ~osmag_file and ~level (hierarchical), defaults
// For each: set-up (construct + initialize), the cold first plan, then every pair planned twice, the second timed
// (warm): p50 / p95 ms, mean path length, failures. Prints one table row per planner, level and map. Times are this
// thread's CPU time (robust on a shared machine); --wall: wall-clock.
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

#include <costmap_2d/costmap_2d.h>
#include <global_planner/planner_core.h>
#include <navfn/navfn_ros.h>
#include <ros/ros.h>

#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"
#include "osmag_llm/planner/hierarchical_planner.h"
#include "osmag_llm/planner/map_adapter.h"
#include "osmag_llm/render/render_map.h"
#include "osmag_llm/ros/osmag_global_planner.h"

using namespace osmag::nav;
using Clock = std::chrono::steady_clock;

namespace
{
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
  return v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1)];
}

geometry_msgs::PoseStamped poseAt(const Vec2& p)
{
  geometry_msgs::PoseStamped s;
  s.header.frame_id = "osmag";
  s.pose.position.x = p.x;
  s.pose.position.y = p.y;
  s.pose.orientation.w = 1.0;
  return s;
}

double planLength(const std::vector<geometry_msgs::PoseStamped>& plan)
{
  double l = 0.0;
  for (size_t i = 1; i < plan.size(); ++i)
    l += std::hypot(plan[i].pose.position.x - plan[i - 1].pose.position.x,
                    plan[i].pose.position.y - plan[i - 1].pose.position.y);
  return l;
}

int usage()
{
  std::fprintf(stderr, "usage: osmag_bench_planner_navfn [--resolution R] [--pairs K] [--seed S] [--max-cells N] "
                       "[--wall] MAP.osm ...\n");
  return 2;
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "osmag_bench_planner_navfn", ros::init_options::AnonymousName);
  double res = 0.05, pairs_d = 100, seed_d = 1, max_cells = 40e6;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    double* t = a == "--resolution" ? &res : a == "--pairs" ? &pairs_d : a == "--seed" ? &seed_d
              : a == "--max-cells" ? &max_cells : nullptr;
    if (t)
    {
      char* end = nullptr;
      if (i + 1 >= argc || (*t = std::strtod(argv[i + 1], &end), end == argv[i + 1] || *end))
        return usage();
      ++i;
    }
    else if (a == "--wall")
      g_wall = true;
    else if (!a.empty() && a[0] == '-')
      return usage();
    else
      files.push_back(a);
  }
  if (files.empty() || !(res > 0) || pairs_d < 1)
    return usage();
  if (!ros::master::check())
  {
    std::fprintf(stderr, "osmag_bench_planner_navfn: no ROS master (start roscore; bench/run_bench_planner.sh does)\n");
    return 2;
  }
  ros::NodeHandle pnh("~");
  pnh.setParam("global_planner/use_dijkstra", false);
  pnh.setParam("global_planner/use_grid_path", true);
  pnh.setParam("global_planner/allow_unknown", false);
  pnh.setParam("global_planner/default_tolerance", 0.0);
  pnh.setParam("global_planner/visualize_potential", false);
  pnh.setParam("navfn/allow_unknown", false);
  std::printf("| map | level | grid (cells @ m) | planner | set-up ms | cold ms | warm p50 ms | warm p95 ms | "
              "mean length m | failed |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& file : files)
  {
    const osmag::Map map = osmag::loadMap(file);
    const RouteGraph graph = routeGraphFromMap(map);
    const std::string base = file.substr(file.rfind('/') == std::string::npos ? 0 : file.rfind('/') + 1);
    const osmag::Extent e = osmag::mapExtent(map);
    double r = res;
    while ((e.width() / r + 20) * (e.height() / r + 20) > max_cells)
      r += 0.05;
    std::fprintf(stderr, "%s: resolution %.2f m%s\n", base.c_str(), r,
                 r != res ? " (the asked one passes --max-cells)" : " (as asked)");
    for (const std::string& level : map.levels())
    {
      const NavGrid grid = renderLevel(map, level, r);
      std::unique_ptr<CostGrid> cost(new CostGrid(grid, CostParams()));
      HierarchicalPlanner hp;
      hp.setLevel(&graph, level, cost.get());
      const GridGeometry& g = grid.geometry;
      costmap_2d::Costmap2D cm(static_cast<unsigned>(g.width), static_cast<unsigned>(g.height), g.resolution,
                               g.origin_x, g.origin_y);
      unsigned char* chars = cm.getCharMap();
      for (size_t i = 0; i < g.size(); ++i)
      {
        const uint8_t c = cost->cost(static_cast<int>(i));
        chars[i] = c == CostGrid::kBlocked ? 254 : static_cast<unsigned char>(1 + (251 * c) / 254);
      }
      std::vector<Vec2> pts;
      for (size_t a = 0; a < graph.areas.size(); ++a)
      {
        Vec2 p;
        if (!graph.areas[a].isStructure() && onLevel(graph.areas[a].levels, level) &&
            hp.pointInArea(static_cast<int>(a), &p))
          pts.push_back(p);
      }
      std::vector<std::pair<size_t, size_t>> chosen;
      std::set<std::pair<size_t, size_t>> seen;
      std::mt19937 rng(static_cast<unsigned>(seed_d));
      const size_t possible = pts.size() < 2 ? 0 : pts.size() * (pts.size() - 1) / 2;
      while (chosen.size() < std::min(static_cast<size_t>(pairs_d), possible))
      {
        size_t i = rng() % pts.size(), j = rng() % pts.size();
        if (i == j)
          continue;
        if (i > j)
          std::swap(i, j);
        if (seen.insert(std::make_pair(i, j)).second)
          chosen.push_back(std::make_pair(i, j));
      }
      pnh.setParam("osmag/osmag_file", file);
      pnh.setParam("osmag/level", level);
      for (int which = 0; which < 3; ++which)
      {
        const char* names[3] = {"navfn (NavfnROS defaults)", "global_planner (A*, grid path)",
                                "osmag (OsmagGlobalPlanner, hierarchical)"};
        const double ts = nowMs();
        std::unique_ptr<nav_core::BaseGlobalPlanner> planner;
        if (which == 0)
        {
          navfn::NavfnROS* p = new navfn::NavfnROS();
          planner.reset(p);
          p->initialize("navfn", &cm, "osmag");
        }
        else if (which == 1)
        {
          global_planner::GlobalPlanner* p = new global_planner::GlobalPlanner();
          planner.reset(p);
          p->initialize("global_planner", &cm, "osmag");
        }
        else
        {
          osmag_llm::OsmagGlobalPlanner* p = new osmag_llm::OsmagGlobalPlanner();
          planner.reset(p);
          p->initialize("osmag", &cm, "osmag");
        }
        const double setup_ms = (nowMs() - ts);
        std::vector<double> warm;
        double cold_ms = 0.0, len = 0.0;
        int failed = 0;
        std::vector<geometry_msgs::PoseStamped> plan;
        for (size_t k = 0; k < chosen.size(); ++k)
        {
          const geometry_msgs::PoseStamped s = poseAt(pts[chosen[k].first]), t = poseAt(pts[chosen[k].second]);
          const double t0 = nowMs();
          const bool ok1 = planner->makePlan(s, t, plan);
          if (k == 0)
            cold_ms = (nowMs() - t0);
          const double t1 = nowMs();
          const bool ok = planner->makePlan(s, t, plan) && ok1;
          const double ms = (nowMs() - t1);
          if (!ok || plan.empty())
          {
            ++failed;
            continue;
          }
          warm.push_back(ms);
          len += planLength(plan);
        }
        std::printf("| %s | %s | %dx%d @ %.2f | %s | %.1f | %.1f | %.2f | %.2f | %.1f | %d |\n", base.c_str(),
                    level.c_str(), g.width, g.height, r, names[which], setup_ms, cold_ms, percentile(warm, 0.5),
                    percentile(warm, 0.95), warm.empty() ? 0.0 : len / warm.size(), failed);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
