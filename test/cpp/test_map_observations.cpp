// The observations overlay in the C++ map model (osmag::loadMapWithObservations, observations.h): a node of the map
// replaced by its observation moves (same pinned stable id, new room), a new node is added, the map alone when
// there is no file, bad overlays are refused naming the file.  Same semantics as test/python/test_observations.py.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "osmag_llm/map/observations.h"
#include "osmag_llm/osmag_map.h"

namespace
{

std::string writeTemp(const std::string& name, const std::string& text)
{
  const std::string path = std::string(::testing::TempDir()) + name;
  std::ofstream(path) << text;
  return path;
}

const osmag::Area& areaNamed(const osmag::Map& m, const std::string& name)
{
  for (const osmag::Area& a : m.areas())
    if (a.name == name)
      return a;
  throw std::runtime_error("no area " + name);
}

osmag::Point centroid(const osmag::Area& a)
{
  double x = 0, y = 0;
  for (const osmag::Point& p : a.polygon)
  {
    x += p.x;
    y += p.y;
  }
  return osmag::Point(x / a.polygon.size(), y / a.polygon.size());
}

std::string nodeXml(const std::string& id, double lat, double lon, const std::string& tags)
{
  char buf[160];
  std::snprintf(buf, sizeof(buf), "  <node id='%s' visible='true' lat='%.11f' lon='%.11f'>\n", id.c_str(), lat, lon);
  return std::string(buf) + tags + "  </node>\n";
}

TEST(Observations, AMovedNodeKeepsItsIdAndChangesRoom)
{
  const osmag::Map base = osmag::loadMap(OSMAG_DEMO_MAP);
  const osmag::SemanticNode* kettle = base.semanticBySid("ocf410c");
  ASSERT_NE(kettle, nullptr);
  ASSERT_EQ(base.areas()[static_cast<size_t>(kettle->room)].name, "kitchen");
  const osmag::Point target = centroid(areaNamed(base, "lounge"));
  double lat = 0, lon = 0;
  base.frame().inverse(target, &lat, &lon);
  const std::string tags =
      "    <tag k='semantic_osmAG:object_name' v='kettle'/>\n    <tag k='level' v='1'/>\n"
      "    <tag k='semantic_osmAG:id' v='ocf410c'/>\n    <tag k='semantic_osmAG:missed_count' v='0'/>\n"
      "    <tag k='semantic_osmAG:last_seen' v='2026-12-12T05:00:00Z'/>\n";
  const std::string cup = "    <tag k='semantic_osmAG:object_name' v='measuring cup'/>\n    <tag k='level' v='1'/>\n";
  const std::string obs = writeTemp("obs_moved.osm", "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6'>\n" +
                                                         nodeXml(kettle->id, lat, lon, tags) +
                                                         nodeXml("-999999", lat, lon + 2e-6, cup) + "</osm>\n");
  const osmag::Map m = osmag::loadMapWithObservations(OSMAG_DEMO_MAP, obs);
  const osmag::SemanticNode* moved = m.semanticBySid("ocf410c");
  ASSERT_NE(moved, nullptr);
  EXPECT_EQ(moved->id, kettle->id);
  EXPECT_EQ(m.areas()[static_cast<size_t>(moved->room)].name, "lounge");
  EXPECT_NEAR(moved->x, target.x, 0.01);
  EXPECT_NEAR(moved->y, target.y, 0.01);
  EXPECT_EQ(moved->tags.at("semantic_osmAG:last_seen"), "2026-12-12T05:00:00Z");
  EXPECT_EQ(m.semanticNodes().size(), base.semanticNodes().size() + 1);
  bool found_cup = false;
  for (const osmag::SemanticNode& s : m.semanticNodes())
    if (s.label == "measuring cup")
    {
      found_cup = true;
      EXPECT_EQ(m.areas()[static_cast<size_t>(s.room)].name, "lounge");
    }
  EXPECT_TRUE(found_cup);
  EXPECT_EQ(m.areas().size(), base.areas().size());
  EXPECT_EQ(m.passages().size(), base.passages().size());
  std::remove(obs.c_str());
}

TEST(Observations, NoFileIsTheMapAlone)
{
  const osmag::Map a = osmag::loadMap(OSMAG_DEMO_MAP);
  const osmag::Map b = osmag::loadMapWithObservations(OSMAG_DEMO_MAP, "");
  const osmag::Map c = osmag::loadMapWithObservations(OSMAG_DEMO_MAP, "/nonexistent/obs.osm");
  EXPECT_EQ(a.semanticNodes().size(), b.semanticNodes().size());
  EXPECT_EQ(a.semanticNodes().size(), c.semanticNodes().size());
  EXPECT_EQ(osmag::canonicalJson(a), osmag::canonicalJson(b));
}

TEST(Observations, BadOverlaysAreRefusedNamingTheFile)
{
  const std::string way = writeTemp("obs_way.osm", "<osm><way id='1'/></osm>");
  try
  {
    osmag::loadMapWithObservations(OSMAG_DEMO_MAP, way);
    FAIL() << "a <way> in an observations file was accepted";
  }
  catch (const osmag::MapError& e)
  {
    EXPECT_NE(std::string(e.what()).find("only <node"), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), way);
  }
  const std::string broken = writeTemp("obs_broken.osm", "<osm><node id='1'");
  EXPECT_THROW(osmag::loadMapWithObservations(OSMAG_DEMO_MAP, broken), osmag::MapError);
  std::remove(way.c_str());
  std::remove(broken.c_str());
}

TEST(Observations, OnlyObjectsAndViewpointsOfTheMapCanBeReplaced)
{
  // -1001 is a vertex of the building's outline, -1000 the root node: replacing them would move the geometry
  for (const char* id : { "-1001", "-1000" })
  {
    const std::string vertex = writeTemp("obs_vertex.osm", std::string("<osm>\n<node id='") + id +
                                                               "' lat='31.1797' lon='121.5912'/>\n</osm>");
    try
    {
      osmag::loadMapWithObservations(OSMAG_DEMO_MAP, vertex);
      FAIL() << "an observation replaced map node " << id;
    }
    catch (const osmag::MapError& e)
    {
      EXPECT_NE(std::string(e.what()).find("is no object or viewpoint"), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), vertex);
      EXPECT_EQ(e.line(), 2);
    }
    std::remove(vertex.c_str());
  }
  // a comment or a processing instruction in the file is no error (the Python model the same)
  const std::string commented = writeTemp("obs_commented.osm",
                                          "<osm><!-- a note --><?pi x?><node id='-99999' lat='31.17959' "
                                          "lon='121.5911'><tag k='semantic_osmAG:object_name' v='mug'/>"
                                          "<tag k='level' v='1'/></node></osm>");
  const osmag::Map m = osmag::loadMapWithObservations(OSMAG_DEMO_MAP, commented);
  bool mug = false;
  for (const auto& n : m.semanticNodes())
    mug = mug || n.label == "mug";
  EXPECT_TRUE(mug);
  std::remove(commented.c_str());
}

TEST(Observations, ErrorsAndWarningsNameTheirOwnFileAndLine)
{
  // an observation node's bad latitude: the observations file and its line (not the merged text's)
  const std::string head = "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6'>\n\n";
  const std::string tail = "    <tag k='semantic_osmAG:object_name' v='cup'/>\n  </node>\n</osm>\n";
  const std::string bad = writeTemp("obs_bad_lat.osm", head + "  <node id='-999999' lat='abc' lon='121.59'>\n" + tail);
  try
  {
    osmag::loadMapWithObservations(OSMAG_DEMO_MAP, bad);
    FAIL() << "lat 'abc' was accepted";
  }
  catch (const osmag::MapError& e)
  {
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(std::string(e.what()), bad + ":4: node -999999: lat 'abc' is not a number");
  }
  // a node far outside the building: its warnings name the observations file and line; the map's own warnings
  // and elements keep the map's lines
  const osmag::Map base = osmag::loadMap(OSMAG_DEMO_MAP);
  char node[160];
  std::snprintf(node, sizeof(node), "  <node id='-999999' lat='%.8f' lon='%.8f'>\n", base.frame().originLat() + 0.01,
                base.frame().originLon() + 0.01);
  const std::string far = writeTemp("obs_far.osm", head + node + tail);
  const osmag::Map m = osmag::loadMapWithObservations(OSMAG_DEMO_MAP, far);
  std::vector<std::string> mine, others, expected;
  for (const osmag::MapWarning& w : m.warnings())
    (w.element.find("node -999999") != std::string::npos ? mine : others).push_back(w.str());
  for (const osmag::MapWarning& w : base.warnings())
    expected.push_back(w.str());
  ASSERT_FALSE(mine.empty());
  for (const std::string& w : mine)
    EXPECT_EQ(w.rfind(far + ":4: node -999999", 0), 0u) << w;
  EXPECT_EQ(others, expected);
  ASSERT_EQ(m.areas().size(), base.areas().size());
  for (size_t i = 0; i < base.areas().size(); ++i)
    EXPECT_EQ(m.areas()[i].line, base.areas()[i].line) << base.areas()[i].id;
  const osmag::SemanticNode* kettle = m.semanticBySid("ocf410c");
  ASSERT_NE(kettle, nullptr);
  EXPECT_EQ(kettle->line, base.semanticBySid("ocf410c")->line);
  std::remove(bad.c_str());
  std::remove(far.c_str());
}

TEST(Observations, TwoObservationsOfOneNodeAreRefused)
{
  const std::string mug = "<tag k='semantic_osmAG:object_name' v='mug'/></node>\n";
  const std::string dup = writeTemp("obs_dup.osm", "<osm>\n<node id='-99999' lat='31.17959' lon='121.5911'>" + mug +
                                                       "<node id='-99999' lat='31.17960' lon='121.5911'>" + mug +
                                                       "</osm>\n");
  try
  {
    osmag::loadMapWithObservations(OSMAG_DEMO_MAP, dup);
    FAIL() << "two observations of one node were merged";
  }
  catch (const osmag::MapError& e)
  {
    EXPECT_EQ(e.file(), dup);
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("duplicate node id"), std::string::npos) << e.what();
  }
  std::remove(dup.c_str());
}

}  // namespace
