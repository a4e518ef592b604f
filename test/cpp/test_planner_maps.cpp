// gtest of the planners on real map files: hierarchical vs full A* on every level of the demo map and of every map
// in ../shared/maps (skipped when absent), and approach poses for every semantic node of the demo map.
// Needs the map model (osmag_map) and the rasterizer (osmag_render).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"
#include "osmag_llm/planner/approach_pose.h"
#include "osmag_llm/planner/hierarchical_planner.h"
#include "osmag_llm/planner/map_adapter.h"
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/render_map.h"

using namespace osmag::nav;

#ifndef OSMAG_PACKAGE_DIR
#define OSMAG_PACKAGE_DIR "."
#endif

namespace
{
const std::string kPackage = OSMAG_PACKAGE_DIR;

std::string demoMap()
{
  return kPackage + "/maps/demo_building.osm";
}

std::vector<std::string> sharedMaps()
{
  std::vector<std::string> out;
  const std::string dir = kPackage + "/../shared/maps";
  DIR* d = opendir(dir.c_str());
  if (!d)
    return out;
  while (dirent* e = readdir(d))
  {
    const std::string n = e->d_name;
    if (n.size() > 4 && n.substr(n.size() - 4) == ".osm")
      out.push_back(dir + "/" + n);
  }
  closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

bool exists(const std::string& p)
{
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

CostParams testCost()
{
  CostParams p;
  p.robot_radius = 0.25;
  p.inflation_margin = 0.2;
  return p;
}

/// 0.05 m unless the grid would pass ~6 M cells (cad_small.osm is not to scale): then the next multiple of 0.05 m.
double resolutionFor(const osmag::Map& map)
{
  const osmag::Extent e = osmag::mapExtent(map);
  double r = 0.05;
  while ((e.width() / r + 20) * (e.height() / r + 20) > 6e6)
    r += 0.05;
  return r;
}

struct Level
{
  NavGrid grid;
  CostGrid cost;
  HierarchicalPlanner hp;
};

struct Stats
{
  int pairs = 0, compared = 0, fallbacks = 0, unreachable = 0;
  double worst_cost = 0.0, worst_length = 0.0;
  size_t exp_full = 0, exp_hier = 0;
  double ms_full = 0.0, ms_hier = 0.0;
};

// Plans between points of rooms of one level, full and hierarchical; checks and accumulates.
void compareLevel(const RouteGraph& graph, Level& L, const std::string& name, Stats* st)
{
  std::vector<Vec2> pts;
  std::vector<int> areas;
  for (size_t a = 0; a < graph.areas.size(); ++a)
  {
    const RouteArea& A = graph.areas[a];
    if (A.isStructure() || !onLevel(A.levels, L.hp.level()))
      continue;
    Vec2 p;
    if (L.hp.pointInArea(static_cast<int>(a), &p))
    {
      pts.push_back(p);
      areas.push_back(static_cast<int>(a));
    }
  }
  HierarchicalOptions full;
  full.enabled = false;
  const size_t n = pts.size();
  // every pair when few, else a fixed stride through them (the farthest pairs included)
  const size_t stride = n * (n - 1) / 2 > 120 ? (n * (n - 1) / 2) / 120 + 1 : 1;
  size_t k = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j, ++k)
    {
      if (k % stride)
        continue;
      ++st->pairs;
      const HierarchicalResult f = L.hp.plan(pts[i], pts[j], PlanOptions(), full);
      const HierarchicalResult h = L.hp.plan(pts[i], pts[j]);
      if (!f.plan.ok())
      {
        ++st->unreachable;
        EXPECT_FALSE(h.plan.ok()) << name << ": hierarchical found a path full A* did not";
        continue;
      }
      ASSERT_TRUE(h.plan.ok()) << name << " " << graph.areas[static_cast<size_t>(areas[i])].label() << " -> "
                               << graph.areas[static_cast<size_t>(areas[j])].label() << ": " << h.plan.message;
      ++st->compared;
      st->fallbacks += h.mode == "fallback";
      const double rc = h.plan.cost / f.plan.cost, rl = h.plan.grid_length / f.plan.grid_length;
      st->worst_cost = std::max(st->worst_cost, rc);
      st->worst_length = std::max(st->worst_length, rl);
      EXPECT_LE(rc, 1.03) << name << " " << graph.areas[static_cast<size_t>(areas[i])].label() << " -> "
                          << graph.areas[static_cast<size_t>(areas[j])].label() << " mode " << h.mode;
      EXPECT_LE(rl, 1.05) << name << " " << graph.areas[static_cast<size_t>(areas[i])].label() << " -> "
                          << graph.areas[static_cast<size_t>(areas[j])].label() << " mode " << h.mode;
      st->exp_full += f.expanded_total;
      st->exp_hier += h.expanded_total;
      st->ms_full += f.total_ms;
      st->ms_hier += h.total_ms;
    }
}

void runMap(const std::string& file)
{
  const osmag::Map map = osmag::loadMap(file);
  const RouteGraph graph = routeGraphFromMap(map);
  Stats st;
  const double res = resolutionFor(map);
  for (const std::string& level : map.levels())
  {
    std::unique_ptr<Level> L(new Level);
    L->grid = renderLevel(map, level, res);
    L->cost.reset(L->grid, testCost());
    L->hp.setLevel(&graph, level, &L->cost);
    compareLevel(graph, *L, file + " level " + level, &st);
  }
  std::printf("[ planner ] %s @ %.2f m: %d pairs, %d compared, %d unreachable, %d fallbacks; worst cost ratio %.4f, worst "
              "length ratio %.4f; expanded full %zu / hierarchical %zu; ms full %.1f / hierarchical %.1f\n",
              file.c_str(), res, st.pairs, st.compared, st.unreachable, st.fallbacks, st.worst_cost, st.worst_length,
              st.exp_full, st.exp_hier, st.ms_full, st.ms_hier);
  EXPECT_GT(st.compared, 0) << file;
}
}  // namespace

TEST(PlannerMaps, HierarchicalWithinThreePercentOfFullOnTheDemoMap)
{
  if (!exists(demoMap()))
    GTEST_SKIP() << demoMap() << " is absent";
  runMap(demoMap());
}

TEST(PlannerMaps, HierarchicalWithinThreePercentOfFullOnTheSharedMaps)
{
  const std::vector<std::string> maps = sharedMaps();
  if (maps.empty())
    GTEST_SKIP() << "../shared/maps is absent";
  for (const std::string& f : maps)
    runMap(f);
}

TEST(PlannerMaps, ApproachPoseForEverySemanticNodeOfTheDemoMap)
{
  if (!exists(demoMap()))
    GTEST_SKIP() << demoMap() << " is absent";
  const osmag::Map map = osmag::loadMap(demoMap());
  const RouteGraph graph = routeGraphFromMap(map);
  ApproachParams ap;
  int ok = 0, viewpoints_own = 0;
  for (const std::string& level : map.levels())
  {
    std::unique_ptr<Level> L(new Level);
    L->grid = renderLevel(map, level, 0.05);
    CostParams cp;  // the navigator's defaults
    L->cost.reset(L->grid, cp);
    L->hp.setLevel(&graph, level, &L->cost);
    ApproachPlanner planner(&L->cost, &L->hp.labels(), &graph);
    const GridGeometry& g = L->grid.geometry;
    for (const SemanticTarget& t : graph.targets)
    {
      if (!sameLevel(t.level, level))
        continue;
      const ApproachResult r = planner.approach(t, ap);
      ASSERT_TRUE(r.ok) << t.sid << " (" << t.kind << " '" << t.label << "'): " << r.message;
      const int i = g.index(g.worldToCell(r.position));
      EXPECT_FALSE(L->cost.blocked(i)) << t.sid;
      EXPECT_EQ(t.area, L->hp.labels().at(i)) << t.sid << " pose in another area";
      if (t.isViewpoint() && r.distance == 0.0)
      {
        ++viewpoints_own;
      }
      else if (!t.isViewpoint())
      {
        EXPECT_GE(r.distance, ap.min_distance - 1e-9) << t.sid;
        EXPECT_LE(r.distance, ap.max_distance + 1e-9) << t.sid;
        EXPECT_TRUE(planner.lineOfSight(r.position, t.position, ap)) << t.sid;
      }
      ++ok;
    }
  }
  std::printf("[ planner ] approach poses: %d of %zu semantic nodes, %d viewpoints at their own pose\n", ok,
              graph.targets.size(), viewpoints_own);
  EXPECT_EQ(static_cast<int>(graph.targets.size()), ok);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
