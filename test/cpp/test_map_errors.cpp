// Hard errors (osmag::MapError: file, line, element, message) and the warnings of untidy maps.
// test/data/errors/errors.json is shared with test/python/test_map_errors.py.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "osmag_llm/osmag_map.h"
#include "test_map_json.h"
#include "test_map_util.h"

namespace
{

// ---------------------------------------------------------------------------------------------- error vectors
TEST(ErrorVectors, EveryCaseFailsNamingTheCulprit)
{
  const testjson::Value doc = testjson::parseFile(testutil::dataDir("errors/errors.json"));
  const testjson::Value& cases = doc["cases"];
  ASSERT_GT(cases.size(), 10u);
  for (const auto& kv : cases.obj)
  {
    const std::string path = testutil::dataDir("errors/" + kv.first);
    const testjson::Value& want = kv.second;
    SCOPED_TRACE(kv.first);
    try
    {
      osmag::loadMap(path);
      ADD_FAILURE() << kv.first << " loaded without error";
    }
    catch (const osmag::MapError& e)
    {
      const std::string what = e.what();
      for (const testjson::Value& part : want["contains"].arr)
        EXPECT_NE(what.find(part.str), std::string::npos) << what << " lacks '" << part.str << "'";
      EXPECT_EQ(e.file(), path);
      EXPECT_NE(what.find(path), std::string::npos);
      if (!want["line"].isNull())
      {
        EXPECT_EQ(e.line(), static_cast<int>(want["line"].num)) << what;
      }
      EXPECT_EQ(e.element(), want["element"].str) << what;
      EXPECT_EQ(what, osmag::MapError::format(e.message(), e.file(), e.line(), e.element()));
    }
  }
}

TEST(ErrorVectors, EveryErrorFileIsListed)
{
  const testjson::Value doc = testjson::parseFile(testutil::dataDir("errors/errors.json"));
  std::vector<std::string> listed, files;
  for (const auto& kv : doc["cases"].obj)
    listed.push_back(kv.first);
  for (const std::string& f : testutil::listFiles(testutil::dataDir("errors"), ".osm"))
    files.push_back(testutil::baseName(f));
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(files, listed);
}

TEST(MapErrorType, WhatIsFileLineElementMessage)
{
  const osmag::MapError e("boom", "a.osm", 12, "way -1 'x'");
  EXPECT_STREQ(e.what(), "a.osm:12: way -1 'x': boom");
  EXPECT_EQ(e.file(), "a.osm");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.element(), "way -1 'x'");
  EXPECT_EQ(e.message(), "boom");
  EXPECT_STREQ(osmag::MapError("m").what(), "<map>: m");
  EXPECT_STREQ(osmag::MapError("m", "f", 0, "node 1").what(), "f: node 1: m");
  const std::runtime_error& base = e;  // catchable as std::runtime_error
  EXPECT_STREQ(base.what(), e.what());
}

// ---------------------------------------------------------------------------------------------- inline cases
struct Case
{
  const char* name;
  const char* xml;
  const char* contains;
  int line;  // -1: not checked
  const char* element;
};

const char* const kN = "<node id='1' lat='31' lon='121'/>";

std::string osm(const std::string& body)
{
  return "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6'>\n" + body + "\n</osm>\n";
}

void expectError(const std::string& xml, const std::string& contains, int line, const std::string& element)
{
  try
  {
    osmag::loadMapFromString(xml, "inline.osm");
    ADD_FAILURE() << "no error for:\n" << xml;
  }
  catch (const osmag::MapError& e)
  {
    EXPECT_NE(std::string(e.what()).find(contains), std::string::npos) << e.what();
    if (line >= 0)
    {
      EXPECT_EQ(e.line(), line) << e.what();
    }
    EXPECT_EQ(e.element(), element) << e.what();
    EXPECT_EQ(e.file(), "inline.osm");
  }
}

TEST(HardErrors, XmlLevel)
{
  expectError("", "empty file", 0, "");
  expectError(" \n\t\r\n", "empty file", 0, "");
  expectError("hello", "not well-formed XML", 1, "");
  expectError("<osm>", "not well-formed XML", -1, "");
  expectError("<osm/><osm/>", "not well-formed XML: Extra content at the end of the document", 1, "");
  expectError("<osm a='1' a='2'/>", "Attribute a redefined", 1, "");
  expectError("<osm a='<'/>", "Unescaped '<'", 1, "");
  expectError("<osm>\x01</osm>", "invalid character", 1, "");
  expectError("<osm a='\xff'/>", "not proper UTF-8", 1, "");
  expectError("<osm>]]></osm>", "']]>' not allowed", 1, "");
  expectError("<osm><!-- a -- b --></osm>", "Double hyphen", 1, "");
  expectError(" <?xml version='1.0'?><osm/>", "XML declaration allowed only at the start", 1, "");
  expectError("<?xml encoding='UTF-8'?><osm/>", "expecting version", 1, "");
  expectError("<?xml version='1.0' encoding='EBCDIC'?><osm/>", "Unsupported encoding EBCDIC", 1, "<?xml?>");
  expectError("<?xml version='2.0'?><osm/>", "Unsupported version '2.0'", 1, "");
  expectError("<?xml version='1.0' foo='x'?><osm/>", "'?>' expected", 1, "");
  expectError("<?xml version='1.0' encoding='ascii'?><osm a='\xC3\xA9'/>", "US-ASCII", 1, "");
  expectError("<osm xmlns:p=''/>", "Empty XML namespace", 1, "");
  expectError("<osm xmlns:a:b='u'/>", "Failed to parse QName", 1, "");
  expectError("<osm/>\n<!DOCTYPE x>", "not well-formed XML", 2, "");
  expectError("<x:osm/>", "Namespace prefix x on osm is not defined", 1, "");
  expectError("<osm xmlns='urn:x'/>", "root element is <{urn:x}osm>, expected <osm>", 1, "<{urn:x}osm>");
  expectError("\n<gpx/>", "root element is <gpx>, expected <osm>", 2, "<gpx>");
  // libxml2's depth limit (lxml, the Python model): 257 nested elements are read, 258 are not
  for (int n : { 256, 257 })
  {
    std::string deep = "<osm>";
    for (int i = 0; i < n; ++i)
      deep += "<a>";
    for (int i = 0; i < n; ++i)
      deep += "</a>";
    if (n == 256)
      expectError(deep + "</osm>", "no <node> elements", 1, "<osm>");
    else
      expectError(deep + "</osm>", "Excessive depth in document: 256", 1, "");
  }
  // and its name and attribute value lengths
  expectError("<osm><" + std::string(50001, 'n') + "/></osm>", "Name too long", 1, "");
  expectError("<osm><node v='" + std::string(10000001, 'v') + "'/></osm>", "AttValue length too long", 1, "");
}

TEST(HardErrors, DoctypeAndEntitiesAreRefused)
{
  expectError("<?xml version='1.0'?>\n<!DOCTYPE osm [<!ENTITY a 'b'>]>\n<osm><node id='1' lat='1' lon='1'/></osm>",
              "DOCTYPE/DTD is not allowed", 2, "<!DOCTYPE>");
  expectError("<!doctype osm><osm/>", "DOCTYPE/DTD is not allowed", 1, "<!DOCTYPE>");
  expectError("<!DOCTYPE osm SYSTEM 'file:///etc/passwd'><osm/>", "DOCTYPE", 1, "<!DOCTYPE>");
  // an entity without a declaration is not well-formed: refused, never resolved
  expectError(osm("<node id='-1' lat='1' lon='1'><tag k='name' v='&xxe;'/></node>"), "Entity 'xxe' not defined", 3,
              "");
  expectError(osm("<node id='-1' lat='1' lon='1'>&lol;</node>"), "Entity 'lol' not defined", 3, "");
  expectError(osm("<node id='-1' lat='1' lon='1'><tag k='a' v='&#0;'/></node>"), "invalid xmlChar value 0", 3, "");
  expectError(osm("<node id='-1' lat='1' lon='1'><tag k='a' v='& b'/></node>"), "no name", 3, "");
}

TEST(HardErrors, ModelLevel)
{
  expectError(osm(""), "no <node> elements: not an osmAG map", 2, "<osm>");
  expectError(osm("<node lat='1' lon='1'/>"), "node without id", 3, "node");
  expectError(osm("<node id='' lat='1' lon='1'/>"), "node without id", 3, "node");
  expectError(osm(std::string(kN) + "\n<node id='1' lat='1' lon='1'/>"), "duplicate node id", 4, "node 1");
  expectError(osm("<node id='5' lon='1'/>"), "missing lat", 3, "node 5");
  expectError(osm("<node id='5' lat='1'/>"), "missing lon", 3, "node 5");
  expectError(osm("<node id='5' lat='1' lon='east'/>"), "lon 'east' is not a number", 3, "node 5");
  expectError(osm("<node id='5' lat='-90.5' lon='1'/>"), "lat -90.5 is out of range [-90, 90]", 3, "node 5");
  expectError(osm("<node id='5' lat='1' lon='180.000001'/>"), "lon 180.000001 is out of range [-180, 180]", 3,
              "node 5");
  expectError(osm("<node id='5' lat='inf' lon='1'/>"), "lat inf is out of range", 3, "node 5");
  expectError(osm(std::string(kN) + "\n<way><nd ref='1'/></way>"), "way without id", 4, "way");
  expectError(osm(std::string(kN) + "\n<way id='7'/>\n<way id='7'/>"), "duplicate way id", 5, "way 7");
  expectError(osm(std::string(kN) + "\n<way id='7'>\n<nd ref='1'/>\n<nd ref='2'/></way>"),
              "references node 2 which does not exist", 6, "way 7");
  expectError(osm(std::string(kN) + "\n<way id='7'><nd/></way>"), "references node None which does not exist", 4,
              "way 7");
  // areas need 3 distinct points, passages 2 distinct nodes
  const std::string nodes = "<node id='1' lat='31' lon='121'/><node id='2' lat='31.0001' lon='121'/>"
                            "<node id='3' lat='31.0001' lon='121.0001'/><node id='4' lat='31' lon='121'/>\n";
  expectError(osm(nodes + "<way id='9'><nd ref='1'/><nd ref='2'/><nd ref='1'/>"
                          "<tag k='osmAG:type' v='area'/><tag k='name' v='r'/></way>"),
              "area has 2 distinct points, needs at least 3", 4, "way 9 'r'");
  // node 4 has node 1's coordinates: 2 distinct points
  expectError(osm(nodes + "<way id='9'><nd ref='1'/><nd ref='2'/><nd ref='4'/><nd ref='1'/>"
                          "<tag k='osmAG:type' v='area'/></way>"),
              "area has 2 distinct points", 4, "way 9");
  expectError(osm(nodes + "<way id='9'><tag k='osmAG:type' v='area'/></way>"), "area has 0 distinct points", 4,
              "way 9");
  expectError(osm(nodes + "<way id='9'><nd ref='1'/><tag k='osmAG:type' v='passage'/></way>"),
              "passage has 1 distinct nodes, needs 2", 4, "way 9");
  expectError(osm(nodes + "<way id='9'><nd ref='1'/><nd ref='1'/><tag k='osmAG:type' v='passage'/></way>"),
              "passage has 1 distinct nodes, needs 2", 4, "way 9");
}

TEST(HardErrors, FileLevel)
{
  char tmpl[] = "/tmp/osmag_map_test_XXXXXX";
  const int fd = ::mkstemp(tmpl);
  ASSERT_GE(fd, 0);
  const std::string body = "<osm>" + std::string(5000, ' ') + "</osm>";
  ASSERT_EQ(::write(fd, body.data(), body.size()), static_cast<ssize_t>(body.size()));
  ::close(fd);
  osmag::LoadOptions opt;
  opt.max_bytes = 1000;
  try
  {
    osmag::loadMap(tmpl, opt);
    ADD_FAILURE() << "size limit not enforced";
  }
  catch (const osmag::MapError& e)
  {
    EXPECT_NE(std::string(e.what()).find("over the limit of 1000 bytes"), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), tmpl);
  }
  ::unlink(tmpl);
  try
  {
    osmag::loadMap("/nonexistent/dir/nope.osm");
    ADD_FAILURE() << "missing file loaded";
  }
  catch (const osmag::MapError& e)
  {
    EXPECT_NE(std::string(e.what()).find("cannot read file: No such file or directory"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(osmag::loadMap("/"), osmag::MapError);  // a directory
  EXPECT_EQ(osmag::kDefaultMaxBytes, 200u * 1024u * 1024u);
}

// ---------------------------------------------------------------------------------------------- accepted XML
TEST(XmlInput, WhatLxmlAcceptsLoads)
{
  // BOM, comments, PIs, CDATA, CRLF, character references, namespaced extras, latin-1
  const std::string body = "<node id='1' lat='31' lon='121'><tag k='name' v='root'/></node>"
                           "<!-- c --><?pi x?><x:extra xmlns:x='urn:e'/><![CDATA[ <not> ]]>"
                           "<node id='2' lat='31.0001' lon='121'><tag k='semantic_osmAG:object_name' "
                           "v='caf&#233; &amp; &#x4E2D;'/></node>";
  const osmag::Map m = osmag::loadMapFromString("\xEF\xBB\xBF" + osm(body));
  ASSERT_EQ(m.semanticNodes().size(), 1u);
  EXPECT_EQ(m.semanticNodes()[0].label, "caf\xC3\xA9 & \xE4\xB8\xAD");
  const osmag::Map l = osmag::loadMapFromString(
      "<?xml version='1.0' encoding='ISO-8859-1'?>\n<osm><node id='1' lat='31' lon='121'>"
      "<tag k='semantic_osmAG:object_name' v='caf\xE9'/></node></osm>");
  EXPECT_EQ(l.semanticNodes()[0].label, "caf\xC3\xA9");
}

TEST(XmlInput, AttributeWhiteSpaceIsNormalisedLikeXml)
{
  // literal tab / newline / CRLF in an attribute value become one space each; character references stay
  const std::string xml = osm("<node id='1' lat='31' lon='121'><tag k='semantic_osmAG:observed_object' "
                              "v='a\tb\r\nc&#10;d;e'/></node>");
  const osmag::Map m = osmag::loadMapFromString(xml);
  ASSERT_EQ(m.semanticNodes().size(), 1u);
  EXPECT_EQ(m.semanticNodes()[0].label, "a b c\nd;e");
  EXPECT_EQ(m.semanticNodes()[0].observed, (std::vector<std::string>{ "a b c", "d", "e" }));
}

TEST(XmlInput, ElementLineIsTheEndOfTheStartTag)
{
  // libxml2 (Python) reports an element at the line where its start tag ends
  const std::string xml = "<osm>\n<node id='1'\n lat='31' lon='121'\n/>\n<node id='1' lat='1' lon='1'/></osm>";
  try
  {
    osmag::loadMapFromString(xml);
    ADD_FAILURE();
  }
  catch (const osmag::MapError& e)
  {
    EXPECT_EQ(e.line(), 5);
  }
  const osmag::Map m = osmag::loadMapFromString("<osm>\n<node id='1'\n lat='31' lon='121'\n/>\n</osm>");
  EXPECT_EQ(m.nodes()[0].line, 4);
}

// ---------------------------------------------------------------------------------------------- warnings
std::map<std::string, int> codesOf(const std::string& xml)
{
  return osmag::loadMapFromString(xml).warningCodes();
}

// A 10 m x 10 m room "a" at the origin and a node inside / outside, built in metres.
std::string roomMap(const std::string& extra_nodes, const std::string& extra_ways = "",
                    const std::string& room_tags = "")
{
  const osmag::GeoFrame f(31.0, 121.0);
  auto node = [&](const std::string& id, double x, double y, const std::string& tags) {
    double lat, lon;
    f.inverse(osmag::Point(x, y), &lat, &lon);
    char buf[256];
    std::snprintf(buf, sizeof(buf), "<node id='%s' lat='%.10f' lon='%.10f'>%s</node>\n", id.c_str(), lat, lon,
                  tags.c_str());
    return std::string(buf);
  };
  std::string s = node("-1", 0, 0, "<tag k='name' v='root'/>");
  s += node("-2", 10, 0, "") + node("-3", 10, 10, "") + node("-4", 0, 10, "");
  s += extra_nodes.empty() ? "" : extra_nodes;
  s += "<way id='-10'><nd ref='-1'/><nd ref='-2'/><nd ref='-3'/><nd ref='-4'/><nd ref='-1'/>"
       "<tag k='osmAG:type' v='area'/><tag k='name' v='a'/><tag k='level' v='1'/>" +
       room_tags + "</way>\n";
  return osm(s + extra_ways);
}

std::string nodeAt(const std::string& id, double x, double y, const std::string& tags)
{
  const osmag::GeoFrame f(31.0, 121.0);
  double lat, lon;
  f.inverse(osmag::Point(x, y), &lat, &lon);
  char buf[512];
  std::snprintf(buf, sizeof(buf), "<node id='%s' lat='%.10f' lon='%.10f'>%s</node>\n", id.c_str(), lat, lon,
                tags.c_str());
  return buf;
}

TEST(Warnings, CleanRoomHasNone)
{
  const osmag::Map m = osmag::loadMapFromString(roomMap(""));
  EXPECT_TRUE(m.warnings().empty()) << m.warnings()[0].str();
  ASSERT_EQ(m.areas().size(), 1u);
  EXPECT_NEAR(m.areas()[0].area_m2, 100.0, 1e-3);
}

TEST(Warnings, BadValues)
{
  const auto c = codesOf(roomMap(nodeAt("-5", 5, 5,
                                        "<tag k='semantic_osmAG:object_name' v='cup'/>"
                                        "<tag k='semantic_osmAG:z' v='high'/><tag k='semantic_osmAG:yaw' v='nan'/>"),
                                 "", "<tag k='height' v='3 m'/>"));
  EXPECT_EQ(c.at(osmag::warn::kBadValue), 3);
  const osmag::Map m = osmag::loadMapFromString(roomMap("", "", "<tag k='height' v=' 2_5.5 '/>"));
  EXPECT_TRUE(m.areas()[0].has_height);
  EXPECT_EQ(m.areas()[0].height, 25.5);  // Python float() syntax
}

TEST(Warnings, SemanticRooms)
{
  // inside by containment (contained), outside its named parent, in no area, parent that names nothing
  const std::string nodes = nodeAt("-5", 5, 5, "<tag k='semantic_osmAG:object_name' v='cup'/>") +
                            nodeAt("-6", 20, 5, "<tag k='semantic_osmAG:object_name' v='box'/>"
                                                "<tag k='osmAG:parent' v='a'/>") +
                            nodeAt("-7", 30, 30, "<tag k='semantic_osmAG:object_name' v='lost'/>") +
                            nodeAt("-8", 2, 2, "<tag k='semantic_osmAG:object_name' v='pen'/>"
                                               "<tag k='osmAG:parent' v='nowhere'/>");
  const osmag::Map m = osmag::loadMapFromString(roomMap(nodes));
  const auto c = m.warningCodes();
  EXPECT_EQ(c.at(osmag::warn::kSemanticOutsideRoom), 1);
  EXPECT_EQ(c.at(osmag::warn::kSemanticNoRoom), 1);
  EXPECT_EQ(c.at(osmag::warn::kRefInferred), 1);
  std::map<std::string, std::pair<std::string, osmag::RefHow>> got;
  for (const osmag::SemanticNode& s : m.semanticNodes())
    got[s.label] = std::make_pair(s.room_id, s.room_how);
  EXPECT_EQ(got["cup"], std::make_pair(std::string("-10"), osmag::RefHow::Contained));
  EXPECT_EQ(got["box"], std::make_pair(std::string("-10"), osmag::RefHow::ByName));
  EXPECT_EQ(got["lost"], std::make_pair(std::string(), osmag::RefHow::Unresolved));
  EXPECT_EQ(got["pen"], std::make_pair(std::string("-10"), osmag::RefHow::Inferred));
  EXPECT_EQ(m.semanticBySid(m.semanticNodes()[0].sid)->label, "cup");
  EXPECT_EQ(m.semanticIn(0).size(), 3u);
}

TEST(Warnings, DuplicateStableIds)
{
  const std::string nodes =
      nodeAt("-5", 5, 5, "<tag k='semantic_osmAG:object_name' v='cup'/><tag k='semantic_osmAG:id' v='o1'/>") +
      nodeAt("-6", 6, 5, "<tag k='semantic_osmAG:object_name' v='mug'/><tag k='semantic_osmAG:id' v='o1'/>") +
      nodeAt("-7", 7, 5, "<tag k='semantic_osmAG:object_name' v='pot'/><tag k='semantic_osmAG:id' v='rA'/>");
  const osmag::Map m = osmag::loadMapFromString(roomMap(nodes, "", "<tag k='semantic_osmAG:id' v='rA'/>"));
  EXPECT_EQ(m.warningCodes().at(osmag::warn::kDuplicateStableId), 2);
  EXPECT_EQ(m.areas()[0].sid, "rA");
  ASSERT_EQ(m.semanticNodes().size(), 3u);
  EXPECT_EQ(m.semanticNodes()[0].sid, "o1");
  EXPECT_EQ(m.semanticNodes()[1].sid[0], 'o');  // derived
  EXPECT_NE(m.semanticNodes()[1].sid, "o1");
  EXPECT_NE(m.semanticNodes()[2].sid, "rA");
}

TEST(Warnings, ParentCycleIsBroken)
{
  // two areas naming each other as parent: the first one's parent is dropped
  const osmag::GeoFrame f(31.0, 121.0);
  std::string nodes = nodeAt("-1", 0, 0, "<tag k='name' v='root'/>") + nodeAt("-2", 10, 0, "") +
                      nodeAt("-3", 10, 10, "") + nodeAt("-4", 0, 10, "") + nodeAt("-5", 20, 0, "") +
                      nodeAt("-6", 20, 10, "");
  std::string ways = "<way id='-10'><nd ref='-1'/><nd ref='-2'/><nd ref='-3'/><nd ref='-4'/><nd ref='-1'/>"
                     "<tag k='osmAG:type' v='area'/><tag k='name' v='a'/><tag k='osmAG:parent' v='b'/></way>"
                     "<way id='-11'><nd ref='-2'/><nd ref='-5'/><nd ref='-6'/><nd ref='-3'/><nd ref='-2'/>"
                     "<tag k='osmAG:type' v='area'/><tag k='name' v='b'/><tag k='osmAG:parent' v='a'/></way>";
  const osmag::Map m = osmag::loadMapFromString(osm(nodes + ways));
  EXPECT_EQ(m.warningCodes().at(osmag::warn::kRefUnresolved), 1);
  EXPECT_EQ(m.areas()[0].parent, -1);
  EXPECT_EQ(m.areas()[0].parent_how, osmag::RefHow::Unresolved);
  EXPECT_EQ(m.areas()[1].parent, 0);
  EXPECT_EQ(m.refStats().by_name, 2);
}

TEST(Warnings, UntidyVector)
{
  const osmag::Map m = osmag::loadMap(testutil::dataDir("maps/untidy.osm"));
  std::vector<std::string> codes;
  for (const osmag::MapWarning& w : m.warnings())
    codes.push_back(w.code);
  // the Python loader's order: origin, ways, unreferenced nodes, references, names
  EXPECT_EQ(codes.front(), osmag::warn::kNoRoot);
  for (const osmag::MapWarning& w : m.warnings())
    EXPECT_GT(w.line, 0) << w.str();
}

// ---------------------------------------------------------------------------------------------- fuzz regressions
TEST(FuzzRegressions, LoadOrFailCleanly)
{
  const std::vector<std::string> files = testutil::listFiles(testutil::dataDir("fuzz_regressions"), ".osm");
  for (const std::string& f : files)
  {
    SCOPED_TRACE(f);
    try
    {
      const osmag::Map m = osmag::loadMap(f);
      (void)osmag::canonicalJson(m);
    }
    catch (const osmag::MapError&)
    {
    }
  }
}

}  // namespace
