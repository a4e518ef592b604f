// gtest of the rasterizer on real map files: the demo map (maps/demo_building.osm) and every map of ../shared/maps
// (skipped when absent).  On every level: the two areas of every passage are grid-connected (8-connected free
// cells), and a PNG of the level is written (to $OSMAG_RENDER_PNG_DIR, default OSMAG_RENDER_PNG_DIR of the build).
// On the demo map also: closing every door of a room cuts it off, and the grid agrees with the passage graph.
#include <gtest/gtest.h>

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "osmag_llm/map/geometry.h"
#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/grid_io.h"
#include "osmag_llm/render/render_map.h"
#include "render_test_utils.h"

namespace
{
std::string pngDir()
{
  const char* env = std::getenv("OSMAG_RENDER_PNG_DIR");
  std::string dir = env && *env ? env : OSMAG_RENDER_PNG_DIR;
  // mkdir -p
  for (std::size_t k = 1; k <= dir.size(); ++k)
    if (k == dir.size() || dir[k] == '/')
      ::mkdir(dir.substr(0, k).c_str(), 0755);
  return dir;
}

std::vector<std::string> sharedMaps()
{
  std::vector<std::string> out;
  DIR* d = ::opendir(OSMAG_SHARED_MAPS_DIR);
  if (!d)
    return out;
  while (dirent* e = ::readdir(d))
  {
    const std::string n = e->d_name;
    if (n.size() > 4 && n.substr(n.size() - 4) == ".osm")
      out.push_back(std::string(OSMAG_SHARED_MAPS_DIR) + "/" + n);
  }
  ::closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

std::string stem(const std::string& path)
{
  std::string b = path.substr(path.find_last_of('/') + 1);
  return b.substr(0, b.find_last_of('.'));
}

/// 0.05 m unless the map is so large that the grid would pass ~6 M cells (cad_small.osm is not to scale).
double resolutionFor(const osmag::Extent& e)
{
  const double cells = (e.width() + 1.0) * (e.height() + 1.0) / (0.05 * 0.05);
  if (cells <= 6e6)
    return 0.05;
  return std::ceil(std::sqrt((e.width() + 1.0) * (e.height() + 1.0) / 6e6) * 20.0) / 20.0;
}

/// The free cell nearest to `near` whose centre lies in area `area` and in no smaller area of the level
/// (Map::areaAt); {-1, -1} when there is none within `radius`.
std::pair<int, int> representative(const osmag::Map& m, const osmag::Grid& g, int area, const std::string& level,
                                   const osmag::Point& near, double radius)
{
  const osmag::GridSpec& s = g.spec;
  int ci, cj;
  s.worldToCell(near.x, near.y, &ci, &cj);
  const int rc = static_cast<int>(std::ceil(radius / s.resolution));
  std::vector<std::pair<double, std::pair<int, int>>> cand;
  for (int j = std::max(0, cj - rc); j <= std::min(s.height - 1, cj + rc); ++j)
    for (int i = std::max(0, ci - rc); i <= std::min(s.width - 1, ci + rc); ++i)
    {
      if (g.at(i, j) != osmag::kCellFree)
        continue;
      const double dx = s.centreX(i) - near.x, dy = s.centreY(j) - near.y;
      cand.push_back({dx * dx + dy * dy, {i, j}});
    }
  std::sort(cand.begin(), cand.end());
  for (const auto& c : cand)
  {
    const osmag::Point p(s.centreX(c.second.first), s.centreY(c.second.second));
    if (!m.areas()[static_cast<std::size_t>(area)].contains(p))
      continue;
    if (m.areaAt(p, level) == area)
      return c.second;
  }
  return {-1, -1};
}

struct LevelReport
{
  int passages_checked = 0;
  int connected = 0;
  int unplaced = 0;
  std::vector<std::string> failures;
};

LevelReport checkLevel(const osmag::Map& m, const std::string& level, const osmag::Grid& g)
{
  LevelReport rep;
  const std::vector<int> labels = osmag::test::freeComponents(g, true);
  for (int pi : m.passagesOnLevel(level))
  {
    const osmag::Passage& p = m.passages()[static_cast<std::size_t>(pi)];
    if (p.from < 0 || p.to < 0 || p.from == p.to)
      continue;
    const osmag::Area& fa = m.areas()[static_cast<std::size_t>(p.from)];
    const osmag::Area& ta = m.areas()[static_cast<std::size_t>(p.to)];
    if (!fa.onLevel(level) || !ta.onLevel(level))
      continue;
    ++rep.passages_checked;
    const auto a = representative(m, g, p.from, level, p.midpoint(), 3.0);
    const auto b = representative(m, g, p.to, level, p.midpoint(), 3.0);
    if (a.first < 0 || b.first < 0)
    {
      ++rep.unplaced;
      continue;
    }
    const int la = labels[static_cast<std::size_t>(a.second) * g.spec.width + a.first];
    const int lb = labels[static_cast<std::size_t>(b.second) * g.spec.width + b.first];
    if (la == lb)
      ++rep.connected;
    else
      rep.failures.push_back(p.label() + " between " + fa.label() + " and " + ta.label());
  }
  return rep;
}

void renderAndCheckEveryLevel(const std::string& path, bool strict)
{
  const osmag::Map m = osmag::loadMap(path);
  const osmag::Extent e = osmag::mapExtent(m);
  const double r = resolutionFor(e);
  osmag::Rasterizer ras;
  const std::string dir = pngDir();
  for (const std::string& level : m.levels())
  {
    const osmag::RenderInput in = osmag::fromMap(m, level);
    const osmag::Grid g = ras.render(in, osmag::GridSpec::fit(e, r, 0.5));
    const std::string png = dir + "/" + stem(path) + "_level_" + level + ".png";
    osmag::writePng(g, png);
    const LevelReport rep = checkLevel(m, level, g);
    const osmag::GridStats st = osmag::countCells(g);
    std::printf("[ render ] %s level %s: %dx%d at %.2f m, %zu lethal, %zu free; passages %d: %d connected, "
                "%d without a free cell of their own in an area -> %s\n",
                stem(path).c_str(), level.c_str(), g.spec.width, g.spec.height, r, st.lethal, st.free,
                rep.passages_checked, rep.connected, rep.unplaced, png.c_str());
    for (const std::string& f : rep.failures)
      ADD_FAILURE() << stem(path) << " level " << level << ": not grid-connected: " << f;
    if (strict)
      EXPECT_EQ(rep.unplaced, 0) << stem(path) << " level " << level;
    EXPECT_GT(st.free, 0u);
    EXPECT_GT(st.lethal, 0u);
  }
}
}  // namespace

TEST(RasterizerMaps, DemoMapEveryPassageConnects)
{
  renderAndCheckEveryLevel(OSMAG_DEMO_MAP, true);
}

TEST(RasterizerMaps, SharedMapsEveryPassageConnects)
{
  const std::vector<std::string> maps = sharedMaps();
  if (maps.empty())
    GTEST_SKIP() << "no maps in " << OSMAG_SHARED_MAPS_DIR;
  for (const std::string& path : maps)
  {
    SCOPED_TRACE(path);
    renderAndCheckEveryLevel(path, false);
  }
}

// A door tagged "1.0" between two rooms of level "1" (test vector level_spelling) is a door of level 1's grid: it
// was on no level the areas have, so the grid walled the rooms off from each other.
TEST(RasterizerMaps, ADoorTaggedInAnotherSpellingOfItsLevelIsCarved)
{
  const osmag::Map m = osmag::loadMap(std::string(OSMAG_TEST_MAPS_DIR) + "/level_spelling.osm");
  ASSERT_EQ(m.levels(), std::vector<std::string>({"1"}));
  const osmag::Grid g = osmag::Rasterizer().render(osmag::fromMap(m, "1"),
                                                   osmag::GridSpec::fit(osmag::mapExtent(m), 0.05, 0.5));
  const LevelReport rep = checkLevel(m, "1", g);
  EXPECT_EQ(rep.passages_checked, 1);
  EXPECT_EQ(rep.connected, 1);
  EXPECT_TRUE(rep.failures.empty());
}

TEST(RasterizerMaps, DemoMapClosingEveryDoorOfARoomCutsItOff)
{
  const osmag::Map m = osmag::loadMap(OSMAG_DEMO_MAP);
  const osmag::Extent e = osmag::mapExtent(m);
  osmag::Rasterizer ras;
  const osmag::GridSpec spec = osmag::GridSpec::fit(e, 0.05, 0.5);
  int rooms = 0;
  for (const std::string& level : m.levels())
  {
    for (int ai : m.areasOnLevel(level))
    {
      const osmag::Area& a = m.areas()[static_cast<std::size_t>(ai)];
      if (a.isStructure() || a.area_type == "outside")
        continue;
      osmag::MapRenderOptions mo;
      std::vector<int> doors;
      for (int pi : m.passagesOnLevel(level))
      {
        const osmag::Passage& p = m.passages()[static_cast<std::size_t>(pi)];
        if (p.from == ai || p.to == ai)
        {
          mo.closed_passages.push_back(p.id);
          doors.push_back(pi);
        }
      }
      if (doors.empty())
        continue;
      ++rooms;
      const osmag::Grid g = ras.render(osmag::fromMap(m, level, mo), spec);
      const std::vector<int> labels = osmag::test::freeComponents(g, true);
      for (int pi : doors)
      {
        const osmag::Passage& p = m.passages()[static_cast<std::size_t>(pi)];
        const int other = p.from == ai ? p.to : p.from;
        const auto ra = representative(m, g, ai, level, p.midpoint(), 3.0);
        const auto rb = representative(m, g, other, level, p.midpoint(), 3.0);
        ASSERT_GE(ra.first, 0) << a.label();
        ASSERT_GE(rb.first, 0) << m.areas()[static_cast<std::size_t>(other)].label();
        EXPECT_NE(labels[static_cast<std::size_t>(ra.second) * g.spec.width + ra.first],
                  labels[static_cast<std::size_t>(rb.second) * g.spec.width + rb.first])
            << "level " << level << ": " << a.label() << " still reaches "
            << m.areas()[static_cast<std::size_t>(other)].label() << " with all its doors closed";
      }
    }
  }
  EXPECT_GT(rooms, 20);
}

TEST(RasterizerMaps, DemoMapGridComponentsMatchThePassageGraph)
{
  // two rooms of a level are grid-connected exactly when the passage graph of that level joins them
  const osmag::Map m = osmag::loadMap(OSMAG_DEMO_MAP);
  const osmag::Extent e = osmag::mapExtent(m);
  osmag::Rasterizer ras;
  const osmag::GridSpec spec = osmag::GridSpec::fit(e, 0.05, 0.5);
  for (const std::string& level : m.levels())
  {
    // close a door so that the graph has more than one component: the corridor-side doors of two rooms
    osmag::MapRenderOptions mo;
    std::set<int> closed;
    for (int pi : m.passagesOnLevel(level))
    {
      const osmag::Passage& p = m.passages()[static_cast<std::size_t>(pi)];
      if (closed.size() < 3 && (pi % 3) == 0)
      {
        mo.closed_passages.push_back(p.id);
        closed.insert(pi);
      }
    }
    const osmag::Grid g = ras.render(osmag::fromMap(m, level, mo), spec);
    const std::vector<int> labels = osmag::test::freeComponents(g, true);
    // union-find over the open passages of this level
    std::vector<int> parent(m.areas().size());
    for (std::size_t k = 0; k < parent.size(); ++k)
      parent[k] = static_cast<int>(k);
    std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
    for (int pi : m.passagesOnLevel(level))
    {
      const osmag::Passage& p = m.passages()[static_cast<std::size_t>(pi)];
      if (closed.count(pi) || p.from < 0 || p.to < 0)
        continue;
      parent[find(p.from)] = find(p.to);
    }
    std::map<int, int> label_of;
    for (int ai : m.areasOnLevel(level))
    {
      const osmag::Area& a = m.areas()[static_cast<std::size_t>(ai)];
      if (a.isStructure())
        continue;
      const auto c = representative(m, g, ai, level, osmag::interiorPoint(a.polygon), 50.0);
      ASSERT_GE(c.first, 0) << a.label();
      label_of[ai] = labels[static_cast<std::size_t>(c.second) * g.spec.width + c.first];
    }
    int pairs = 0;
    for (const auto& x : label_of)
      for (const auto& y : label_of)
      {
        if (x.first >= y.first)
          continue;
        ++pairs;
        EXPECT_EQ(find(x.first) == find(y.first), x.second == y.second)
            << "level " << level << ": " << m.areas()[static_cast<std::size_t>(x.first)].label() << " / "
            << m.areas()[static_cast<std::size_t>(y.first)].label();
      }
    EXPECT_GT(pairs, 50);
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
