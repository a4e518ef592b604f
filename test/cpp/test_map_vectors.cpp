// The hand-made test vectors of test/data/maps (*.osm + *.expected.json): the C++ model must give the same facts
// as the Python model's test/python/test_map_vectors.py asserts.  Also: the shared real maps and the demo map load.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "osmag_llm/osmag_map.h"
#include "test_map_json.h"
#include "test_map_util.h"

namespace
{

constexpr double kMM = 1e-3;

std::vector<std::string> vectorFiles()
{
  return testutil::listFiles(testutil::dataDir("maps"), ".expected.json");
}

std::string osmOf(const std::string& expected)
{
  return expected.substr(0, expected.size() - std::string(".expected.json").size()) + ".osm";
}

std::string orNone(const testjson::Value& v)
{
  return v.isNull() ? std::string("None") : v.str;
}

std::string orNone(const std::string& id)
{
  return id.empty() ? std::string("None") : id;
}

class MapVector : public ::testing::TestWithParam<std::string>
{
protected:
  void SetUp() override
  {
    exp_ = testjson::parseFile(GetParam());
    map_ = osmag::loadMap(osmOf(GetParam()));
  }
  testjson::Value exp_;
  osmag::Map map_;
};

TEST(MapVectors, ThereAreVectors)
{
  EXPECT_GE(vectorFiles().size(), 5u);
}

TEST_P(MapVector, CountsLevelsOrigin)
{
  const testjson::Value& c = exp_["counts"];
  EXPECT_EQ(map_.areas().size(), static_cast<size_t>(c["areas"].num));
  EXPECT_EQ(map_.passages().size(), static_cast<size_t>(c["passages"].num));
  EXPECT_EQ(map_.semanticNodes().size(), static_cast<size_t>(c["semantic_nodes"].num));
  EXPECT_EQ(map_.furniture().size(), static_cast<size_t>(c["furniture"].num));
  EXPECT_EQ(map_.levels(), exp_["levels"].strings());
  EXPECT_EQ(std::string(osmag::toString(map_.originSource())), exp_["origin_source"].str);
}

TEST_P(MapVector, Areas)
{
  for (const auto& kv : exp_["areas"].obj)
  {
    const std::string& aid = kv.first;
    const testjson::Value& want = kv.second;
    const osmag::Area* a = map_.area(aid);
    ASSERT_NE(a, nullptr) << aid;
    EXPECT_EQ(a->name, want["name"].str) << aid;
    EXPECT_EQ(a->levels, want["levels"].strings()) << aid;
    EXPECT_EQ(orNone(a->parent_id), orNone(want["parent"])) << aid;
    EXPECT_EQ(std::string(osmag::toString(a->parent_how)), want["parent_how"].str) << aid;
    if (!a->parent_id.empty())
    {
      ASSERT_GE(a->parent, 0);
      EXPECT_EQ(map_.areas()[static_cast<size_t>(a->parent)].id, a->parent_id);
    }
    if (want.has("area_type"))
    {
      EXPECT_EQ(a->area_type, want["area_type"].str) << aid;
    }
    if (want.has("usage"))
    {
      EXPECT_EQ(a->usage, want["usage"].str) << aid;
    }
    if (want.has("description"))
    {
      EXPECT_EQ(a->description, want["description"].str) << aid;
    }
    if (want.has("height"))
    {
      if (want["height"].isNull())
      {
        EXPECT_FALSE(a->has_height) << aid;
      }
      else
      {
        EXPECT_TRUE(a->has_height) << aid;
        EXPECT_EQ(a->height, want["height"].num) << aid;
      }
    }
    if (want.has("polygon"))
    {
      const testjson::Value& poly = want["polygon"];
      ASSERT_EQ(a->polygon.size(), poly.size()) << aid;
      for (size_t i = 0; i < poly.size(); ++i)
      {
        EXPECT_NEAR(a->polygon[i].x, poly[i][0].num, kMM) << aid << " vertex " << i;
        EXPECT_NEAR(a->polygon[i].y, poly[i][1].num, kMM) << aid << " vertex " << i;
      }
    }
  }
}

TEST_P(MapVector, Passages)
{
  for (const auto& kv : exp_["passages"].obj)
  {
    const std::string& pid = kv.first;
    const testjson::Value& want = kv.second;
    const osmag::Passage* p = map_.passage(pid);
    ASSERT_NE(p, nullptr) << pid;
    std::vector<std::pair<std::string, std::string>> got = {
      { orNone(p->from_id), osmag::toString(p->from_how) }, { orNone(p->to_id), osmag::toString(p->to_how) }
    };
    std::vector<std::pair<std::string, std::string>> expect;
    for (size_t i = 0; i < 2; ++i)
      expect.emplace_back(orNone(want["areas"][i]), want["how"][i].str);
    auto byArea = [](const std::pair<std::string, std::string>& x, const std::pair<std::string, std::string>& y) {
      return x.first < y.first;
    };
    std::stable_sort(got.begin(), got.end(), byArea);
    std::stable_sort(expect.begin(), expect.end(), byArea);
    EXPECT_EQ(got, expect) << pid;
    EXPECT_EQ(p->levels, want["levels"].strings()) << pid;
    if (want.has("a"))
    {
      EXPECT_NEAR(p->a.x, want["a"][0].num, kMM) << pid;
      EXPECT_NEAR(p->a.y, want["a"][1].num, kMM) << pid;
      EXPECT_NEAR(p->b.x, want["b"][0].num, kMM) << pid;
      EXPECT_NEAR(p->b.y, want["b"][1].num, kMM) << pid;
    }
  }
}

TEST_P(MapVector, GraphEdges)
{
  std::vector<std::vector<std::string>> got, expect;
  for (const osmag::GraphEdge& e : map_.graphEdges())
  {
    std::string f = map_.areas()[static_cast<size_t>(e.from_area)].id;
    std::string t = map_.areas()[static_cast<size_t>(e.to_area)].id;
    if (t < f)
      std::swap(f, t);
    got.push_back({ f, t, map_.passages()[static_cast<size_t>(e.passage)].id });
  }
  for (const testjson::Value& e : exp_["graph_edges"].arr)
    expect.push_back(e.strings());
  std::sort(got.begin(), got.end());
  std::sort(expect.begin(), expect.end());
  EXPECT_EQ(got, expect);
  // both directions in the area graph
  const osmag::PassageGraph& g = map_.graph();
  for (const auto& e : expect)
  {
    const int f = map_.areaIndex(e[0]), t = map_.areaIndex(e[1]), p = map_.passageIndex(e[2]);
    ASSERT_GE(f, 0);
    ASSERT_GE(t, 0);
    ASSERT_GE(p, 0);
    auto has = [&](int from, int to) {
      for (const osmag::AreaLink& l : g.neighbours(from))
        if (l.passage == p && l.area == to)
          return true;
      return false;
    };
    EXPECT_TRUE(has(f, t)) << e[2];
    EXPECT_TRUE(has(t, f)) << e[2];
    EXPECT_TRUE(g.isDoor(p));
  }
}

TEST_P(MapVector, SemanticNodes)
{
  std::map<std::string, const osmag::SemanticNode*> by_osm;
  for (const osmag::SemanticNode& s : map_.semanticNodes())
    by_osm[s.id] = &s;
  std::set<std::string> want_ids;
  for (const testjson::Value& w : exp_["semantic_nodes"].arr)
    want_ids.insert(w["id"].str);
  std::set<std::string> got_ids;
  for (const auto& kv : by_osm)
    got_ids.insert(kv.first);
  EXPECT_EQ(got_ids, want_ids);
  for (const testjson::Value& want : exp_["semantic_nodes"].arr)
  {
    const std::string id = want["id"].str;
    if (!by_osm.count(id))
      continue;
    const osmag::SemanticNode& s = *by_osm[id];
    EXPECT_EQ(std::string(osmag::toString(s.kind)), want["kind"].str) << id;
    EXPECT_EQ(s.label, want["label"].str) << id;
    EXPECT_NEAR(s.x, want["x"].num, kMM) << id;
    EXPECT_NEAR(s.y, want["y"].num, kMM) << id;
    EXPECT_EQ(s.level, want["level"].str) << id;
    EXPECT_EQ(orNone(s.room_id), orNone(want["room"])) << id;
    EXPECT_EQ(std::string(osmag::toString(s.room_how)), want["room_how"].str) << id;
    if (want.has("sid"))
    {
      EXPECT_EQ(s.sid, want["sid"].str) << id;
    }
    if (want.has("observed"))
    {
      EXPECT_EQ(s.observed, want["observed"].strings()) << id;
    }
    if (want.has("z"))
    {
      EXPECT_TRUE(s.has_z) << id;
      EXPECT_EQ(s.z, want["z"].num) << id;
    }
    if (want.has("yaw"))
    {
      EXPECT_TRUE(s.has_yaw) << id;
      EXPECT_EQ(s.yaw, want["yaw"].num) << id;
    }
    EXPECT_EQ(map_.semanticBySid(s.sid), &s);
  }
}

TEST_P(MapVector, ReferenceStatsAndWarnings)
{
  const testjson::Value& rs = exp_["ref_stats"];
  EXPECT_EQ(map_.refStats().by_id, static_cast<int>(rs["by_id"].num));
  EXPECT_EQ(map_.refStats().by_name, static_cast<int>(rs["by_name"].num));
  EXPECT_EQ(map_.refStats().inferred, static_cast<int>(rs["inferred"].num));
  EXPECT_EQ(map_.refStats().unresolved, static_cast<int>(rs["unresolved"].num));
  std::map<std::string, int> want;
  for (const auto& kv : exp_["warning_codes"].obj)
    want[kv.first] = static_cast<int>(kv.second.num);
  EXPECT_EQ(map_.warningCodes(), want);
  for (const osmag::MapWarning& w : map_.warnings())
  {
    EXPECT_FALSE(w.element.empty()) << w.str();
    EXPECT_FALSE(w.message.empty()) << w.str();
  }
}

TEST_P(MapVector, StableIdsShortUniquePrefixed)
{
  std::set<std::string> sids;
  size_t n = 0;
  for (const osmag::Area& a : map_.areas())
  {
    sids.insert(a.sid);
    ++n;
    EXPECT_EQ(a.sid[0], 'r') << a.id;
    EXPECT_EQ(a.sid.size(), 7u) << a.id;
  }
  for (const osmag::SemanticNode& s : map_.semanticNodes())
  {
    sids.insert(s.sid);
    ++n;
    if (!s.tags.count("semantic_osmAG:id"))
    {
      EXPECT_EQ(s.sid[0], s.kind == osmag::SemanticKind::Object ? 'o' : 'v') << s.id;
      // a '~<osm id>' suffix only when the derived id was taken by an explicit one (sid_clash vector)
      EXPECT_EQ(s.sid.substr(0, s.sid.find('~')).size(), 7u) << s.id;
    }
  }
  EXPECT_EQ(sids.size(), n);
}

std::string vectorName(const ::testing::TestParamInfo<std::string>& info)
{
  std::string n = testutil::baseName(info.param);
  n = n.substr(0, n.find('.'));
  for (char& c : n)
    if (!isalnum(static_cast<unsigned char>(c)))
      c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(TestVectors, MapVector, ::testing::ValuesIn(vectorFiles()), vectorName);

// ---------------------------------------------------------------------------------------------- real maps
TEST(SharedMaps, LoadAndAreConsistent)
{
  const std::string dir = testutil::sharedMapsDir();
  if (dir.empty() || !testutil::isDir(dir))
    GTEST_SKIP() << "../shared/maps is absent";
  const std::vector<std::string> files = testutil::listFiles(dir, ".osm");
  ASSERT_FALSE(files.empty());
  for (const std::string& f : files)
  {
    SCOPED_TRACE(f);
    const osmag::Map m = osmag::loadMap(f);
    EXPECT_FALSE(m.areas().empty());
    for (const osmag::Area& a : m.areas())
    {
      EXPECT_GE(a.polygon.size(), 3u);
      EXPECT_GT(a.area_m2, 0.0);
      EXPECT_FALSE(a.levels.empty());
      if (a.parent >= 0)
      {
        EXPECT_EQ(m.areas()[static_cast<size_t>(a.parent)].id, a.parent_id);
      }
    }
    for (const osmag::Passage& p : m.passages())
      EXPECT_FALSE(p.levels.empty());
  }
}

TEST(SharedMaps, ShanghaiTechFacts)
{
  const std::string f = testutil::sharedMapsDir() + "/shanghaitech_d2_1_2F_3F.osm";
  if (!testutil::isFile(f))
    GTEST_SKIP() << f << " is absent";
  const osmag::Map m = osmag::loadMap(f);
  EXPECT_EQ(m.originSource(), osmag::OriginSource::Root);
  EXPECT_EQ(m.warningCodes().at(osmag::warn::kPassageExtraNodes), 3);  // README: three 3-node passages
  // every reference is a stale id: nothing resolves by id or name
  EXPECT_EQ(m.refStats().by_id, 0);
  EXPECT_EQ(m.refStats().by_name, 0);
  EXPECT_GT(m.refStats().inferred, 0);
  EXPECT_GT(m.graphEdges().size(), 50u);
}

TEST(DemoMap, LoadsClean)
{
  const std::string f = testutil::demoMap();
  if (f.empty() || !testutil::isFile(f))
    GTEST_SKIP() << "maps/demo_building.osm is absent";
  const osmag::Map m = osmag::loadMap(f);
  EXPECT_TRUE(m.warnings().empty());
  EXPECT_FALSE(m.semanticNodes().empty());
  EXPECT_FALSE(m.graphEdges().empty());
}

}  // namespace
