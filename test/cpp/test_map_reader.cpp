// Unit tests of the map reader's building blocks: the flat XML document (attribute decoding, namespaces, the tree's
// links), the builder's id index (dense integer and hashed ids) and the fast paths of float parsing and of "%.7f".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "id_index.h"
#include "osmag_llm/map/errors.h"
#include "pycompat.h"
#include "xml_io.h"

namespace
{

using osmag::detail::IdIndex;
using osmag::detail::StrRef;
using osmag::detail::XmlDoc;
using osmag::detail::XmlElem;

StrRef view(const std::string& s)
{
  return StrRef(s.data(), s.size());
}

TEST(XmlDoc, TreeAttributesAndLines)
{
  const std::string text = "<?xml version='1.0'?>\n<osm a='1'>\n <node id='-1'\n  lat='2'>\n  <tag k='x' v='y'/>\n"
                           " </node>\n <!-- c --><?pi x?>\n <way id='-2'/>\n</osm>\n";
  const XmlDoc doc = osmag::detail::parseXml(text, "t.osm");
  const XmlElem& root = doc.root();
  EXPECT_TRUE(root.name.is("osm"));
  EXPECT_EQ(root.line, 2);
  std::vector<std::string> names;
  std::vector<int> lines;
  for (const XmlElem& c : doc.children(root))
  {
    names.push_back(c.name.str());
    lines.push_back(c.line);
  }
  EXPECT_EQ(names, (std::vector<std::string>{ "node", "way" }));
  EXPECT_EQ(lines, (std::vector<int>{ 4, 8 }));  // the end of the start tag, as libxml2
  const XmlElem& node = doc.elem(root.first_child);
  ASSERT_NE(doc.get(node, "lat"), nullptr);
  EXPECT_EQ(doc.get(node, "lat")->str(), "2");
  EXPECT_EQ(doc.get(node, "lon"), nullptr);
  const XmlElem& tag = doc.elem(node.first_child);
  EXPECT_EQ(doc.get(tag, "v")->str(), "y");
  EXPECT_EQ(tag.first_child, -1);
  EXPECT_EQ(tag.next_sibling, -1);
}

TEST(XmlDoc, AttributeValuesDecoded)
{
  const std::string text = "<osm a='x&#10;y&#9;z' b='t\tu\nv\r\nw\rx\n\ry' c='&lt;&gt;&amp;&quot;&apos;&#x20AC;' "
                           "d='\xEE\x80\x80t&#xE000;'/>";
  const XmlDoc doc = osmag::detail::parseXml(text, "t.osm");
  const XmlElem& root = doc.root();
  EXPECT_EQ(doc.get(root, "a")->str(), "x\ny\tz");            // referenced white space stays
  EXPECT_EQ(doc.get(root, "b")->str(), "t u v w x  y");       // literal: a space per line break (CR LF one, LF CR two)
  EXPECT_EQ(doc.get(root, "c")->str(), "<>&\"'\xE2\x82\xAC");
  EXPECT_EQ(doc.get(root, "d")->str(), "\xEE\x80\x80t\xEE\x80\x80");  // U+E000 is an ordinary character
}

TEST(XmlDoc, NamespacesAsLxml)
{
  const std::string text = "<osm xmlns:p='urn:p'><node p:k='1' k='2'><p:x/></node><way xmlns='urn:d'/></osm>";
  const XmlDoc doc = osmag::detail::parseXml(text, "t.osm");
  const XmlElem& node = doc.elem(doc.root().first_child);
  EXPECT_EQ(doc.attrsEnd(doc.root()) - doc.attrsBegin(doc.root()), 0);  // declarations are not attributes
  EXPECT_EQ(doc.get(node, "{urn:p}k")->str(), "1");
  EXPECT_EQ(doc.get(node, "k")->str(), "2");
  EXPECT_EQ(doc.elem(node.first_child).name.str(), "{urn:p}x");
  EXPECT_EQ(doc.elem(node.next_sibling).name.str(), "{urn:d}way");
  const std::string bad = "<osm><q:node/></osm>";
  EXPECT_THROW(osmag::detail::parseXml(bad, "t.osm"), osmag::MapError);
}

TEST(XmlDoc, ManyAttributesAndDuplicates)
{
  std::string tag = "<osm";
  for (int i = 0; i < 100; ++i)
    tag += " a" + std::to_string(i) + "='" + std::to_string(i) + "'";
  const std::string text = tag + "/>";
  const XmlDoc doc = osmag::detail::parseXml(text, "t.osm");
  EXPECT_EQ(doc.get(doc.root(), "a99")->str(), "99");
  for (const std::string& dup : { tag + " a5='x'/>", tag + " a77='x'/>", std::string("<osm b='1' a='2' b='3'/>") })
  {
    try
    {
      const XmlDoc d = osmag::detail::parseXml(dup, "t.osm");
      ADD_FAILURE() << "no error for a duplicate attribute";
    }
    catch (const osmag::MapError& e)
    {
      EXPECT_NE(std::string(e.what()).find("redefined"), std::string::npos) << e.what();
    }
  }
}

TEST(IdIndex, DenseIntegersAndHashedIds)
{
  // dense negative integers, plus ids that are not canonical integers (hashed): none may alias another
  std::vector<std::string> ids;
  for (int i = 1; i <= 1000; ++i)
    ids.push_back(std::to_string(-i));
  for (const char* s : { "0", "007", "-0", "+5", "5", "a", "", "-", "1e3", "99999999999999999999", "x-1" })
    ids.push_back(s);
  std::vector<StrRef> keys;
  for (const std::string& s : ids)
    keys.push_back(view(s));
  IdIndex index(keys);
  for (size_t i = 0; i < ids.size(); ++i)
    EXPECT_EQ(index.insert(keys[i], static_cast<int>(i)), -1) << ids[i];
  for (size_t i = 0; i < ids.size(); ++i)
    EXPECT_EQ(index.find(keys[i]), static_cast<int>(i)) << ids[i];
  EXPECT_EQ(index.insert(view("-7"), 5000), 6);  // a duplicate: the index stored first
  EXPECT_EQ(index.insert(view("007"), 5000), 1001);
  for (const char* absent : { "-1001", "-00", "1", "6", "-5000", "b", "0071" })
    EXPECT_EQ(index.find(view(absent)), -1) << absent;
}

TEST(IdIndex, SparseIntegersAndGrowth)
{
  // far apart (real OSM ids): all hashed; more keys inserted than announced: the table grows
  std::vector<std::string> ids;
  for (long long i = 0; i < 3000; ++i)
    ids.push_back(std::to_string(1000000007LL * i + 11));
  std::vector<StrRef> keys;
  for (size_t i = 0; i < 10; ++i)
    keys.push_back(view(ids[i]));
  IdIndex index(keys);
  for (size_t i = 0; i < ids.size(); ++i)
    EXPECT_EQ(index.insert(view(ids[i]), static_cast<int>(i)), -1);
  for (size_t i = 0; i < ids.size(); ++i)
    EXPECT_EQ(index.find(view(ids[i])), static_cast<int>(i));
  EXPECT_EQ(index.find(view("12")), -1);
}

TEST(PyCompat, FloatFastPathAgreesWithTheGeneralOne)
{
  for (const char* s : { "31.1795000000", "-121.5", "+7", "0", "-0", "00012.50", "1.", ".5", "1e5", " 1.5", "1_0.5",
                         "1.5 ", "nan", "-inf", "", "-", "+", "1.2.3", "12345678901234567890.123456789",
                         "0.000000000000000000000000000000000000000000000000000000000000000000001" })
  {
    const std::string str(s);
    double a = 0.0, b = 0.0;
    const bool ok_a = osmag::py::parseFloat(str, &a);
    const bool ok_b = osmag::py::parseFloat(str.data(), str.size(), &b);
    EXPECT_EQ(ok_a, ok_b) << s;
    if (ok_a && ok_b)
    {
      EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || (a == b && std::signbit(a) == std::signbit(b))) << s;
    }
  }
}


bool sameDouble(double a, double b)
{
  return (std::isnan(a) && std::isnan(b)) || (a == b && std::signbit(a) == std::signbit(b));
}

TEST(PyCompat, ExactDecimalPathIsStrtod)
{
  // plain decimals of 1..20 integer and 0..25 fraction digits (the exact path takes <= 2^53 and <= 22 of them), and
  // the mantissas around 2^53: parseFloat gives strtod's double, bit for bit
  std::mt19937_64 rng(7);
  std::vector<std::string> texts = { "9007199254740992.0", "9007199254740993.0", "900719925474099.3",
                                     "0.9007199254740993", "1.0000000000000000000001", "0.0000000000000000000001",
                                     "-0.0", "+0.000", "-31.1795000000", "121.5910524522", "000000000000000000001.5" };
  for (int t = 0; t < 200000; ++t)
  {
    std::string s = rng() % 3 == 0 ? "-" : (rng() % 5 == 0 ? "+" : "");
    const int ni = 1 + static_cast<int>(rng() % 20), nf = static_cast<int>(rng() % 26);
    for (int k = 0; k < ni; ++k)
      s += static_cast<char>('0' + rng() % 10);
    s += '.';
    for (int k = 0; k < nf; ++k)
      s += static_cast<char>('0' + rng() % 10);
    if (nf == 0)
      s += '0';
    texts.push_back(s);
    // few digits far after the point: 0.000...ddd with 18..26 fraction digits
    std::string z = "0." + std::string(17 + rng() % 6, '0');
    for (int k = 0, nd = 1 + static_cast<int>(rng() % 4); k < nd; ++k)
      z += static_cast<char>('0' + rng() % 10);
    texts.push_back(z);
  }
  for (const std::string& s : texts)
  {
    double v = 0.0;
    ASSERT_TRUE(osmag::py::parseFloat(s.data(), s.size(), &v)) << s;
    ASSERT_TRUE(sameDouble(v, std::strtod(s.c_str(), nullptr))) << s;
  }
}

TEST(PyCompat, Format7fIsPrintf)
{
  // random magnitudes, coordinates, exact ties of the 8th digit (odd multiples of 1/256: printf rounds them to
  // even), values within an ulp of a tie, signed zeros and the fast path's bound
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> vals = { 0.0, -0.0, 1e-9, -1e-9, 0.00390625, -0.00390625, 0.01171875, 109950.99999999,
                               109951.0, 109951.00000001, 1e300, -1e300, 5e-324, 0.05, 0.15, 0.25, 2.5e-8 };
  for (int t = 0; t < 300000; ++t)
  {
    const double sign = rng() % 2 ? -1.0 : 1.0;
    switch (t % 5)
    {
      case 0:
        vals.push_back(sign * std::pow(10.0, -10.0 + 16.0 * unit(rng)));
        break;
      case 1:
        vals.push_back(sign * (31.0 + unit(rng)));
        break;
      case 2:
        vals.push_back(sign * static_cast<double>(2 * (rng() % 50000000) + 1) / 256.0);
        break;
      case 3:
      {
        const double tie = (static_cast<double>(rng() % 1000000000000ull) + 0.5) / 1e7;
        vals.push_back(sign * std::nextafter(tie, rng() % 2 ? 0.0 : 1e9));
        break;
      }
      default:
        vals.push_back(sign * static_cast<double>(rng() % 2000000000000ull) / 1e7);
    }
  }
  char buf[512];
  for (double v : vals)
  {
    std::snprintf(buf, sizeof(buf), "%.7f", v);
    ASSERT_EQ(osmag::py::format7f(v), std::string(buf)) << v;
  }
}

}  // namespace
