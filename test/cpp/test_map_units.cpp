// Unit tests of the map model's building blocks: Python-compatible text/number handling, levels, stable ids,
// geometry, the WGS84 <-> osmag frame and the id table of the Map's lookups.  Expected values were taken from the
// Python model (python3 -c ...).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "osmag_llm/osmag_map.h"
#include "pycompat.h"

namespace
{

using osmag::Point;
using osmag::Polygon;

TEST(PyCompat, FloatParsingFollowsPython)
{
  double v = 0.0;
  EXPECT_TRUE(osmag::py::parseFloat("1.5", &v));
  EXPECT_EQ(v, 1.5);
  EXPECT_TRUE(osmag::py::parseFloat("  -2e3\n", &v));
  EXPECT_EQ(v, -2000.0);
  EXPECT_TRUE(osmag::py::parseFloat("1_000.25", &v));
  EXPECT_EQ(v, 1000.25);
  EXPECT_TRUE(osmag::py::parseFloat(".5", &v));
  EXPECT_EQ(v, 0.5);
  EXPECT_TRUE(osmag::py::parseFloat("5.", &v));
  EXPECT_EQ(v, 5.0);
  EXPECT_TRUE(osmag::py::parseFloat("+7", &v));
  EXPECT_EQ(v, 7.0);
  EXPECT_TRUE(osmag::py::parseFloat("-InFiNiTy", &v));
  EXPECT_TRUE(std::isinf(v) && v < 0);
  EXPECT_TRUE(osmag::py::parseFloat("nan", &v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(osmag::py::parseFloat("\xC2\xA0" "3\xE3\x80\x80", &v));  // Unicode white space around
  EXPECT_EQ(v, 3.0);
  for (const char* bad : { "", " ", "abc", "1e", "1_", "_1", "1__0", "0x10", "1.2.3", ".", "e5", "1,5", "--1",
                           "infinit", "nan(1)", "1e5_" })
    EXPECT_FALSE(osmag::py::parseFloat(bad, &v)) << bad;
}

TEST(PyCompat, ReprAndRound)
{
  EXPECT_EQ(osmag::py::floatRepr(0.0), "0.0");
  EXPECT_EQ(osmag::py::floatRepr(-0.0), "-0.0");
  EXPECT_EQ(osmag::py::floatRepr(1.0), "1.0");
  EXPECT_EQ(osmag::py::floatRepr(0.1), "0.1");
  EXPECT_EQ(osmag::py::floatRepr(31.17925873434), "31.17925873434");
  EXPECT_EQ(osmag::py::floatRepr(1e-5), "1e-05");
  EXPECT_EQ(osmag::py::floatRepr(0.0001), "0.0001");
  EXPECT_EQ(osmag::py::floatRepr(1e16), "1e+16");
  EXPECT_EQ(osmag::py::floatRepr(123456789012345.6), "123456789012345.6");
  EXPECT_EQ(osmag::py::floatRepr(-5.2789), "-5.2789");
  EXPECT_EQ(osmag::py::floatRepr(1.0 / 3.0), "0.3333333333333333");
  // Python: round(2.00005, 4) == 2.0, round(0.00005, 4) == 0.0001, round(1.23445, 4) == 1.2345 (exact binary
  // values decide, not the decimal text)
  EXPECT_EQ(osmag::py::round4(2.00005), 2.0);
  EXPECT_EQ(osmag::py::round4(0.00005), 0.0001);
  EXPECT_EQ(osmag::py::round4(1.23445), 1.2345);
  EXPECT_EQ(osmag::py::floatRepr(osmag::py::round4(-0.00001)), "-0.0");
}

TEST(PyCompat, StripJsonAndSlices)
{
  EXPECT_EQ(osmag::py::strip(" \t a b \n"), "a b");
  EXPECT_EQ(osmag::py::strip("\xE2\x80\x83x\xC2\x85"), "x");  // U+2003, U+0085
  EXPECT_EQ(osmag::py::strip("\xC3\xA9"), "\xC3\xA9");
  EXPECT_EQ(osmag::py::stripChars("..a.b..", "."), "a.b");
  EXPECT_EQ(osmag::py::jsonString("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
  EXPECT_EQ(osmag::py::jsonString("caf\xC3\xA9 \xF0\x9F\x98\x80"), "\"caf\\u00e9 \\ud83d\\ude00\"");
  EXPECT_EQ(osmag::py::prefixCodepoints("\xC3\xA9\xC3\xA9\xC3\xA9", 2), "\xC3\xA9\xC3\xA9");
  EXPECT_TRUE(osmag::py::validUtf8("ok \xC3\xA9"));
  EXPECT_FALSE(osmag::py::validUtf8("\xC0\xAF"));      // overlong
  EXPECT_FALSE(osmag::py::validUtf8("\xED\xA0\x80"));  // surrogate
  EXPECT_EQ(osmag::py::formatG(-90.0), "-90");
  EXPECT_EQ(osmag::py::format7f(31.123456789), "31.1234568");
}

TEST(Levels, SplitSortOverlap)
{
  EXPECT_EQ(osmag::splitLevels("1;2"), (std::vector<std::string>{ "1", "2" }));
  EXPECT_EQ(osmag::splitLevels(" 1 ; 1;;2 "), (std::vector<std::string>{ "1", "2" }));
  EXPECT_TRUE(osmag::splitLevels("").empty());
  EXPECT_TRUE(osmag::splitLevels(" ; ").empty());
  EXPECT_EQ(osmag::sortedLevels({ "B", "10", "2", "-1", "0.5", "A", "2" }),
            (std::vector<std::string>{ "-1", "0.5", "2", "10", "A", "B" }));
  EXPECT_EQ(osmag::sortedLevels({ "1.0", "1" }), (std::vector<std::string>{ "1", "1.0" }));
  EXPECT_TRUE(osmag::levelsOverlap({ "1", "2" }, { "3", "2" }));
  EXPECT_FALSE(osmag::levelsOverlap({ "1" }, {}));
  EXPECT_TRUE(osmag::sameLevel("1", "1.0"));
  EXPECT_FALSE(osmag::sameLevel("1", "2"));
  EXPECT_EQ(osmag::joinLevels({ "1", "2" }), "1;2");
}

TEST(StableIds, Fnv1aAndKeysMatchPython)
{
  // python3: from osmag_llm.map.stable_id import fnv1a64; "%016x" % fnv1a64("")
  EXPECT_EQ(osmag::fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(osmag::fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(osmag::nodeKey("object", "cup", "1", 31.0, 121.5), "object|cup|1|31.0000000,121.5000000");
  EXPECT_EQ(osmag::areaKey("kitchen", "1;2", 31.123456789, 121.0), "area|kitchen|1;2|31.1234568,121.0000000");
}

TEST(StableIds, ClashesGrowAndDuplicatesGetSuffixes)
{
  // identical keys: base id, then -2, -3 in element id order (numeric ids by |value|)
  const std::vector<osmag::StableIdRequest> dup = { { "-12", "k", "o" }, { "-3", "k", "o" }, { "5", "k", "o" },
                                                    { "x", "other", "o" } };
  const std::vector<std::string> ids = osmag::assignStableIds(dup);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(osmag::fnv1a64("k")));
  const std::string base = std::string("o") + std::string(buf).substr(0, 6);
  EXPECT_EQ(ids[1], base);         // |-3| < |5| < |-12|
  EXPECT_EQ(ids[2], base + "-2");
  EXPECT_EQ(ids[0], base + "-3");
  EXPECT_EQ(ids[3].size(), 7u);
  // the same key under two prefixes does not clash
  const std::vector<std::string> two = osmag::assignStableIds({ { "1", "k", "o" }, { "2", "k", "v" } });
  EXPECT_EQ(two[0].substr(1), two[1].substr(1));
  // find two keys whose first 6 hex digits clash: both get 7+ digits, and differ
  std::map<std::string, std::string> first;
  std::string ka, kb;
  for (int i = 0; i < 200000 && ka.empty(); ++i)
  {
    const std::string k = "key" + std::to_string(i);
    std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(osmag::fnv1a64(k)));
    const std::string six = std::string(buf).substr(0, 6);
    auto it = first.find(six);
    if (it != first.end())
    {
      ka = it->second;
      kb = k;
    }
    else
      first.emplace(six, k);
  }
  ASSERT_FALSE(ka.empty());
  const std::vector<std::string> grown = osmag::assignStableIds({ { "1", ka, "o" }, { "2", kb, "o" } });
  EXPECT_GT(grown[0].size(), 7u);
  EXPECT_EQ(grown[0].size(), grown[1].size());
  EXPECT_NE(grown[0], grown[1]);
  EXPECT_EQ(grown[0].substr(0, 7), grown[1].substr(0, 7));
}

uint64_t constantHash(const std::string&)
{
  return 0x1234;
}

TEST(StableIds, FullHashCollisionsTerminate)
{
  // python3: S.fnv1a64 = lambda t: 0x1234; S.assign_ids({'1':'a','2':'b','3':'b','4':'c'}, {...: 'o'})
  const std::vector<std::string> ids = osmag::assignStableIds(
      { { "1", "a", "o" }, { "2", "b", "o" }, { "3", "b", "o" }, { "4", "c", "o" } }, &constantHash);
  EXPECT_EQ(ids, (std::vector<std::string>{ "o0000000000001234", "o0000000000001234~2", "o0000000000001234~2-2",
                                            "o0000000000001234~3" }));
}

TEST(StableIds, ElementIdOrder)
{
  EXPECT_TRUE(osmag::elementIdLess("-3", "5"));
  EXPECT_TRUE(osmag::elementIdLess("5", "-12"));
  EXPECT_TRUE(osmag::elementIdLess("99999999999999999999", "abc"));  // numeric before text, big ints fine
  EXPECT_TRUE(osmag::elementIdLess("-5", "5"));                      // equal |value|: by text
  EXPECT_FALSE(osmag::elementIdLess("5", "5"));
}

TEST(Geometry, Basics)
{
  const Polygon sq = { Point(0, 0), Point(4, 0), Point(4, 4), Point(0, 4) };
  EXPECT_DOUBLE_EQ(osmag::polygonArea(sq), 16.0);
  const Point c = osmag::polygonCentroid(sq);
  EXPECT_DOUBLE_EQ(c.x, 2.0);
  EXPECT_DOUBLE_EQ(c.y, 2.0);
  EXPECT_TRUE(osmag::pointInPolygon(Point(1, 1), sq));
  EXPECT_FALSE(osmag::pointInPolygon(Point(5, 1), sq));
  const osmag::BBox box = osmag::BBox::of(sq);
  EXPECT_TRUE(osmag::pointInPolygon(Point(1, 1), sq, box));
  EXPECT_FALSE(osmag::pointInPolygon(Point(-1, 1), sq, box));
  EXPECT_DOUBLE_EQ(box.distance(Point(7, 8)), 5.0);
  EXPECT_DOUBLE_EQ(box.distance(Point(1, 1)), 0.0);
  EXPECT_DOUBLE_EQ(osmag::boundaryDistance(Point(1, 2), sq), 1.0);
  EXPECT_DOUBLE_EQ(osmag::pointSegmentDistance(Point(5, 0), Point(0, 0), Point(4, 0)), 1.0);
  EXPECT_TRUE(osmag::pointInOrOn(Point(4.04, 2), sq, 0.05));
  // an L shape whose centroid lies outside: the interior point is inside
  const Polygon u = { Point(0, 0), Point(10, 0), Point(10, 10), Point(9, 10), Point(9, 1), Point(1, 1),
                      Point(1, 10), Point(0, 10) };
  EXPECT_FALSE(osmag::pointInPolygon(osmag::polygonCentroid(u), u));
  EXPECT_TRUE(osmag::pointInPolygon(osmag::interiorPoint(u), u));
}

TEST(Geometry, BoxPreCheckNeverChangesTheAnswer)
{
  const Polygon tri = { Point(-3.2, 1.1), Point(7.9, -2.5), Point(2.2, 9.7) };
  const osmag::BBox box = osmag::BBox::of(tri);
  for (int i = -50; i <= 150; ++i)
    for (int j = -50; j <= 150; ++j)
    {
      const Point p(-4.0 + i * 0.0813, -3.0 + j * 0.0917);
      EXPECT_EQ(osmag::pointInPolygon(p, tri), osmag::pointInPolygon(p, tri, box));
    }
}

TEST(GeoFrame, ForwardInverseAndPythonValues)
{
  const osmag::GeoFrame f(31.0, 121.0);
  const Point o = f.forward(31.0, 121.0);
  EXPECT_NEAR(o.x, 0.0, 1e-9);
  EXPECT_NEAR(o.y, 0.0, 1e-9);
  // python3: LocalTangentPlane(31.0, 121.0).forward(31.001, 121.001)
  const Point p = f.forward(31.001, 121.001);
  EXPECT_NEAR(p.x, 95.50326574, 1e-6);
  EXPECT_NEAR(p.y, 110.86990209, 1e-6);
  double lat, lon;
  f.inverse(Point(123.4, -567.8), &lat, &lon);
  const Point back = f.forward(lat, lon);
  EXPECT_NEAR(back.x, 123.4, 1e-4);
  EXPECT_NEAR(back.y, -567.8, 1e-4);
  const osmag::GeoFrame copy = f;
  EXPECT_EQ(copy.forward(31.001, 121.001), p);
}

}  // namespace

namespace
{

TEST(IdTable, InsertFindGrowCopy)
{
  std::vector<std::string> ids;
  for (int i = 0; i < 5000; ++i)
    ids.push_back(i % 3 ? std::to_string(-i) : "way" + std::to_string(i));
  const auto idOf = [&ids](int k) -> const std::string& { return ids[static_cast<size_t>(k)]; };
  osmag::IdTable t;
  EXPECT_EQ(t.find("x", idOf), -1);  // empty
  t.reserve(10);                     // fewer than inserted: it grows
  for (size_t i = 0; i < ids.size(); ++i)
    EXPECT_TRUE(t.insert(ids[i], static_cast<int>(i), idOf));
  EXPECT_FALSE(t.insert(ids[7], 99, idOf));  // already there
  EXPECT_EQ(t.size(), ids.size());
  const osmag::IdTable copy = t;
  for (size_t i = 0; i < ids.size(); ++i)
    EXPECT_EQ(copy.find(ids[i], idOf), static_cast<int>(i));
  EXPECT_EQ(copy.find("-5000", idOf), -1);
  EXPECT_EQ(copy.find("", idOf), -1);
}

}  // namespace
