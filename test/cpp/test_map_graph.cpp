// The parent tree, the queries of osmag::Map and the passage graph (area graph + door graph).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>

#include "osmag_llm/osmag_map.h"
#include "test_map_util.h"

namespace
{

std::vector<std::string> idsOf(const osmag::Map& m, const std::vector<int>& idx)
{
  std::vector<std::string> out;
  for (int i : idx)
    out.push_back(m.areas()[static_cast<size_t>(i)].id);
  return out;
}

TEST(ParentTree, MultilevelVector)
{
  const osmag::Map m = osmag::loadMap(testutil::dataDir("maps/multilevel.osm"));
  const int building = m.areaIndex("-300"), floor1 = m.areaIndex("-310"), office1 = m.areaIndex("-312");
  ASSERT_GE(building, 0);
  EXPECT_EQ(idsOf(m, m.children(building)), (std::vector<std::string>{ "-310", "-320", "-330" }));
  EXPECT_EQ(idsOf(m, m.ancestors(office1)), (std::vector<std::string>{ "-310", "-300" }));
  EXPECT_EQ(idsOf(m, m.topAreas()), (std::vector<std::string>{ "-300", "-340", "-341" }));
  const std::vector<std::string> leaves = idsOf(m, m.leafAreas());
  EXPECT_EQ(std::count(leaves.begin(), leaves.end(), "-310"), 0);
  EXPECT_EQ(std::count(leaves.begin(), leaves.end(), "-312"), 1);
  EXPECT_EQ(m.areas()[static_cast<size_t>(floor1)].parent, building);
  // queries
  EXPECT_EQ(idsOf(m, m.findAreas("office")), (std::vector<std::string>{ "-312", "-322" }));
  EXPECT_EQ(idsOf(m, m.findAreas("office", "2")), (std::vector<std::string>{ "-322" }));
  EXPECT_EQ(m.findAreas(m.areas()[static_cast<size_t>(office1)].sid).size(), 1u);
  EXPECT_EQ(m.areaBySid(m.areas()[static_cast<size_t>(office1)].sid), &m.areas()[static_cast<size_t>(office1)]);
  EXPECT_EQ(m.areasOnLevel("2").size(), 5u);  // building, floor_2, hall_2, office, stairs
  EXPECT_EQ(m.passagesOnLevel("1").size(), 2u);
  EXPECT_EQ(m.area("nope"), nullptr);
  EXPECT_EQ(m.areaIndex("nope"), -1);
  EXPECT_EQ(m.passage("nope"), nullptr);
  EXPECT_EQ(m.node("nope"), nullptr);
  EXPECT_NE(m.node(m.nodes()[0].id), nullptr);
}

TEST(Queries, AreaAtPrefersRoomsThenSmallest)
{
  const osmag::Map m = osmag::loadMap(testutil::dataDir("maps/two_rooms.osm"));
  // (2.5, 2) is in room_a and in the floor structure: the room wins
  const int a = m.areaAt(osmag::Point(2.5, 2.0));
  ASSERT_GE(a, 0);
  EXPECT_EQ(m.areas()[static_cast<size_t>(a)].name, "room_a");
  EXPECT_EQ(m.areas()[static_cast<size_t>(m.areaAt(osmag::Point(7.5, 2.0), "1"))].name, "room_b");
  const int f = m.areaAt(osmag::Point(2.5, 2.0), "", false);  // smallest regardless of type: still room_a
  EXPECT_EQ(m.areas()[static_cast<size_t>(f)].name, "room_a");
  EXPECT_EQ(m.areaAt(osmag::Point(2.5, 2.0), "7"), -1);
  EXPECT_EQ(m.areaAt(osmag::Point(50, 50)), -1);
  const osmag::BBox b = m.bbox();
  EXPECT_NEAR(b.min_x, 0.0, 1e-3);
  EXPECT_NEAR(b.max_x, 10.0, 1e-3);
  EXPECT_NEAR(b.max_y, 4.0, 1e-3);
  const osmag::Passage& door = m.passages()[0];
  EXPECT_NEAR(door.width(), 1.0, 1e-3);
  EXPECT_NEAR(door.midpoint().x, 5.0, 1e-3);
  EXPECT_NEAR(door.midpoint().y, 1.5, 1e-3);
  EXPECT_EQ(door.level(), "1");
  EXPECT_EQ(door.label(), "way -103 '" + door.name + "'");
}

TEST(PassageGraph, MultilevelDoorsAndDistances)
{
  const osmag::Map m = osmag::loadMap(testutil::dataDir("maps/multilevel.osm"));
  const osmag::PassageGraph& g = m.graph();
  EXPECT_EQ(g.numAreas(), m.areas().size());
  EXPECT_EQ(g.numPassages(), m.passages().size());
  ASSERT_EQ(g.edges().size(), 4u);
  const int hall1 = m.areaIndex("-311"), stairs = m.areaIndex("-330");
  const int d313 = m.passageIndex("-313"), d314 = m.passageIndex("-314"), d324 = m.passageIndex("-324");
  // hall_1 has two doors: office (6,4.5) and stairs (6,6.5), 2 m apart
  EXPECT_EQ(g.doors(hall1), (std::vector<int>{ d313, d314 }));
  EXPECT_NEAR(g.inAreaDistance(hall1, d313, d314), 2.0, 1e-3);
  EXPECT_EQ(g.inAreaDistance(hall1, d313, d313), 0.0);
  EXPECT_EQ(g.inAreaDistance(stairs, d313, d314), -1.0);  // d313 does not open onto the stairs
  EXPECT_NEAR(g.doorPoint(d313).x, 6.0, 1e-3);
  EXPECT_NEAR(g.doorPoint(d313).y, 4.5, 1e-3);
  // door links are symmetric and their weights are the midpoint distances
  for (size_t p = 0; p < m.passages().size(); ++p)
    for (const osmag::DoorLink& l : g.doorLinks(static_cast<int>(p)))
    {
      bool back = false;
      for (const osmag::DoorLink& r : g.doorLinks(l.door))
        back = back || (r.door == static_cast<int>(p) && r.area == l.area && r.distance == l.distance);
      EXPECT_TRUE(back);
      const osmag::Point a = g.doorPoint(static_cast<int>(p)), b = g.doorPoint(l.door);
      EXPECT_DOUBLE_EQ(l.distance, std::hypot(a.x - b.x, a.y - b.y));
      EXPECT_DOUBLE_EQ(l.distance, g.inAreaDistance(l.area, static_cast<int>(p), l.door));
    }
  // the stairs join the two levels: from the level-1 office door one reaches the level-2 office door
  std::set<int> seen{ d313 };
  std::queue<int> q;
  q.push(d313);
  while (!q.empty())
  {
    const int d = q.front();
    q.pop();
    for (const osmag::DoorLink& l : g.doorLinks(d))
      if (seen.insert(l.door).second)
        q.push(l.door);
  }
  EXPECT_TRUE(seen.count(m.passageIndex("-323")));
  EXPECT_TRUE(seen.count(d324));
  // area graph neighbours
  std::set<int> nb;
  for (const osmag::AreaLink& l : g.neighbours(stairs))
    nb.insert(l.area);
  EXPECT_EQ(nb, (std::set<int>{ hall1, m.areaIndex("-321") }));
}

TEST(PassageGraph, HalfResolvedPassagesAreNotDoors)
{
  const osmag::Map m = osmag::loadMap(testutil::dataDir("maps/stale_refs.osm"));
  const osmag::PassageGraph& g = m.graph();
  for (size_t i = 0; i < m.passages().size(); ++i)
  {
    const osmag::Passage& p = m.passages()[i];
    const bool door = p.from >= 0 && p.to >= 0 && p.from != p.to;
    EXPECT_EQ(g.isDoor(static_cast<int>(i)), door) << p.id;
    if (!door)
    {
      EXPECT_TRUE(g.doorLinks(static_cast<int>(i)).empty());
    }
  }
}

TEST(PassageGraph, RealMapsDijkstraOverDoors)
{
  const std::string f = testutil::sharedMapsDir() + "/shanghaitech_d2_1_2F_3F.osm";
  if (!testutil::isFile(f))
    GTEST_SKIP() << f << " is absent";
  const osmag::Map m = osmag::loadMap(f);
  const osmag::PassageGraph& g = m.graph();
  ASSERT_FALSE(g.edges().empty());
  // shortest door-to-door distances from the first door: finite, and the triangle inequality holds per link
  const int src = g.edges().front().passage;
  std::vector<double> dist(m.passages().size(), std::numeric_limits<double>::infinity());
  dist[static_cast<size_t>(src)] = 0.0;
  typedef std::pair<double, int> QE;
  std::priority_queue<QE, std::vector<QE>, std::greater<QE>> pq;
  pq.push(QE(0.0, src));
  while (!pq.empty())
  {
    const QE top = pq.top();
    pq.pop();
    if (top.first > dist[static_cast<size_t>(top.second)])
      continue;
    for (const osmag::DoorLink& l : g.doorLinks(top.second))
    {
      const double nd = top.first + l.distance;
      if (nd < dist[static_cast<size_t>(l.door)])
      {
        dist[static_cast<size_t>(l.door)] = nd;
        pq.push(QE(nd, l.door));
      }
    }
  }
  size_t reached = 0;
  for (size_t i = 0; i < dist.size(); ++i)
    if (std::isfinite(dist[i]))
    {
      ++reached;
      for (const osmag::DoorLink& l : g.doorLinks(static_cast<int>(i)))
        EXPECT_LE(dist[static_cast<size_t>(l.door)], dist[i] + l.distance + 1e-9);
    }
  EXPECT_GT(reached, 10u);
}

}  // namespace
