// The lexical pre-scan of OSM XML (class PreScan, declared in xml_prescan.h) and its character helpers: validates
// what tinyxml2 lets through, with the messages of lxml/libxml2 as the Python model uses it
// (src/osmag_llm/map/xml_io.py), and writes the text tinyxml2 parses.  parseXml (xml_io.cpp) runs it.
#include "xml_prescan.h"

#include <cstring>

#include <set>

#include "xml_io.h"

namespace osmag
{
namespace detail
{

namespace
{

const char* const kEsc = "\xEE\x80\x80";  // U+E000, escape of the pre-scan in attribute values

bool validXmlChar(unsigned long v)
{
  return v == 0x9 || v == 0xA || v == 0xD || (v >= 0x20 && v <= 0xD7FF) || (v >= 0xE000 && v <= 0xFFFD) ||
         (v >= 0x10000 && v <= 0x10FFFF);
}

}  // namespace

/// Undo the pre-scan's escapes in an attribute value after XML's white-space normalisation of literal ones.
std::string decodeAttr(const char* v)
{
  if (!std::strpbrk(v, "\t\n\r\xEE"))
    return std::string(v);  // nothing to undo or normalise: most values (one copy instead of a char at a time)
  std::string out;
  for (const char* p = v; *p; ++p)
  {
    const char c = *p;
    if (c == '\t' || c == '\n' || c == '\r')
    {
      out += ' ';
    }
    else if (c == '\xEE' && p[1] == '\x80' && p[2] == '\x80' && p[3])
    {
      const char n = p[3];
      if (n == 't')
        out += '\t';
      else if (n == 'n')
        out += '\n';
      else if (n == 'r')
        out += '\r';
      else
        out += kEsc;  // U+E000 U+E000
      p += n == '\xEE' ? 5 : 3;
    }
    else
    {
      out += c;
    }
  }
  return out;
}

void appendUtf8(std::string* out, unsigned long cp)
{
  if (cp < 0x80)
  {
    out->push_back(static_cast<char>(cp));
  }
  else if (cp < 0x800)
  {
    out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
  else if (cp < 0x10000)
  {
    out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
  else
  {
    out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

size_t PreScan::reference(size_t p, bool in_attr)
{
  const size_t amp = p;
  ++p;
  if (p < s_.size() && s_[p] == '#')
  {
    ++p;
    bool hex = false;
    if (p < s_.size() && s_[p] == 'x')
    {
      hex = true;
      ++p;
    }
    unsigned long v = 0;
    size_t nd = 0;
    while (p < s_.size())
    {
      const char c = s_[p];
      int d;
      if (c >= '0' && c <= '9')
        d = c - '0';
      else if (hex && c >= 'a' && c <= 'f')
        d = c - 'a' + 10;
      else if (hex && c >= 'A' && c <= 'F')
        d = c - 'A' + 10;
      else
        break;
      v = v * (hex ? 16 : 10) + static_cast<unsigned long>(d);
      if (v > 0x10FFFF)
        v = 0x110000;  // saturate
      ++nd;
      ++p;
    }
    if (p >= s_.size() || s_[p] != ';')
      fail("xmlParseCharRef: invalid xmlChar value " + std::to_string(nd ? v : 0), p);
    ++p;
    if (nd == 0 || !validXmlChar(v))
      fail("xmlParseCharRef: invalid xmlChar value " + std::to_string(nd ? v : 0), p);
    if (!in_attr)
      return p;  // text content is never read: validated only
    // In attribute values every character reference becomes its character, so that tinyxml2 never decodes one.
    // '\t' '\n' '\r' must survive the white-space normalisation of literal ones (XML: literal -> space):
    // they are written as U+E000 + 't' / 'n' / 'r', and a real U+E000 as U+E000 U+E000 (see decodeAttr).
    flushTo(amp, p);
    switch (v)
    {
      case '\t':
        out_ += kEsc;
        out_ += 't';
        break;
      case '\n':
        out_ += kEsc;
        out_ += 'n';
        break;
      case '\r':
        out_ += kEsc;
        out_ += 'r';
        break;
      case 0xE000:
        out_ += kEsc;
        out_ += kEsc;
        break;
      case '<':
        out_ += "&lt;";
        break;
      case '&':
        out_ += "&amp;";
        break;
      case '"':
        out_ += "&quot;";
        break;
      case '\'':
        out_ += "&apos;";
        break;
      default:
        appendUtf8(&out_, v);
    }
    return p;
  }
  const size_t e = readName(p);
  if (e == p)
    fail("xmlParseEntityRef: no name", p);
  const std::string name = s_.substr(p, e - p);
  if (e >= s_.size() || s_[e] != ';')
    fail("EntityRef: expecting ';'", e);
  if (name != "amp" && name != "lt" && name != "gt" && name != "quot" && name != "apos")
    fail("Entity '" + name + "' not defined", e + 1);
  return e + 1;  // copied as is
}

void PreScan::comment()
{
  const size_t body = pos_ + 4;
  const size_t end = s_.find("-->", body);
  if (end == std::string::npos)
    fail("Comment not terminated", pos_);
  const size_t dd = s_.find("--", body);
  if (dd < end || (end > body && s_[end - 1] == '-'))
    fail("Double hyphen within comment", dd < end ? dd : end - 1);
  pos_ = end + 3;
}

void PreScan::cdata()
{
  if (depth_ == 0)
    fail("StartTag: invalid element name", pos_ + 1);
  const size_t end = s_.find("]]>", pos_ + 9);
  if (end == std::string::npos)
    fail("CData section not finished", pos_);
  pos_ = end + 3;
}

void PreScan::pi()
{
  const size_t t = pos_ + 2;
  const size_t e = readName(t);
  if (e == t)
    fail("xmlParsePI : no target name", t);
  std::string target = s_.substr(t, e - t);
  for (char& c : target)
    if (c >= 'A' && c <= 'Z')
      c = static_cast<char>(c - 'A' + 'a');
  if (target == "xml")
    fail("XML declaration allowed only at the start of the document", e);
  if (e < s_.size() && !isXmlSpace(s_[e]) && s_.compare(e, 2, "?>") != 0)
    fail("ParsePI: PI " + s_.substr(t, e - t) + " space expected", e);
  const size_t end = s_.find("?>", e);
  if (end == std::string::npos)
    fail("ParsePI: PI " + s_.substr(t, e - t) + " never end ...", pos_);
  // tinyxml2 takes every PI for an XML declaration and refuses it after the prolog: drop it, keep its lines
  flushTo(pos_, end + 2);
  for (size_t k = pos_; k < end; ++k)
    if (s_[k] == '\n')
      out_ += '\n';
  pos_ = end + 2;
}

void PreScan::endTag()
{
  const size_t n0 = pos_ + 2;
  const size_t n1 = readName(n0);
  if (n1 == n0)
    fail("StartTag: invalid element name", n0);
  const std::string name = s_.substr(n0, n1 - n0);
  const size_t p = skipSpace(n1);
  if (p >= s_.size() || s_[p] != '>')
    fail("expected '>'", p);
  if (open_.empty())
    fail("StartTag: invalid element name", pos_ + 1);
  if (open_.back().first != name)
    fail("Opening and ending tag mismatch: " + open_.back().first + " line " + std::to_string(open_.back().second) +
             " and " + name,
         p);
  open_.pop_back();
  --depth_;
  if (depth_ == 0)
    root_done_ = true;
  pos_ = p + 1;
}

void PreScan::startTag()
{
  if (root_done_)
    fail("Extra content at the end of the document", pos_);
  const size_t n0 = pos_ + 1;
  const size_t n1 = readName(n0);
  if (n1 == n0)
    fail("StartTag: invalid element name", n0);
  const std::string name = s_.substr(n0, n1 - n0);
  std::set<std::string> seen;
  size_t p = n1;
  bool empty = false;
  while (true)
  {
    const size_t q = skipSpace(p);
    if (q >= s_.size())
      fail("Couldn't find end of Start Tag " + name, q);
    if (s_[q] == '>')
    {
      p = q + 1;
      break;
    }
    if (s_[q] == '/')
    {
      if (q + 1 < s_.size() && s_[q + 1] == '>')
      {
        p = q + 2;
        empty = true;
        break;
      }
      fail("Couldn't find end of Start Tag " + name, q);
    }
    if (q == p)
      fail("attributes construct error", q);
    const size_t a1 = readName(q);
    if (a1 == q)
      fail("error parsing attribute name", q);
    const std::string attr = s_.substr(q, a1 - q);
    size_t r = skipSpace(a1);
    if (r >= s_.size() || s_[r] != '=')
      fail("Specification mandates value for attribute " + attr, r);
    r = skipSpace(r + 1);
    if (r >= s_.size() || (s_[r] != '"' && s_[r] != '\''))
      fail("AttValue: \" or ' expected", r);
    const char quote = s_[r];
    ++r;
    while (true)
    {
      if (r >= s_.size())
        fail("AttValue: ' expected", r);
      const char c = s_[r];
      if (c == quote)
        break;
      if (c == '<')
        fail("Unescaped '<' not allowed in attributes values", r);
      if (c == '&')
      {
        r = reference(r, true);
        continue;
      }
      if (c == '\xEE' && s_.compare(r, 3, kEsc) == 0)
      {
        flushTo(r, r + 3);
        out_ += kEsc;
        out_ += kEsc;
        r += 3;
        continue;
      }
      ++r;
    }
    if (!seen.insert(attr).second)
      fail("Attribute " + attr + " redefined", r);
    p = r + 1;
  }
  start_lines_.push_back(lineAt(p - 1));
  root_started_ = true;
  if (!empty)
  {
    ++depth_;
    if (depth_ > kMaxElementDepth)
      fail("Excessive depth in document: " + std::to_string(kMaxElementDepth) + " (osmAG maps need 3)", p - 1);
    open_.emplace_back(name, lineAt(p - 1));
  }
  else if (depth_ == 0)
  {
    root_done_ = true;
  }
  pos_ = p;
}

void PreScan::text()
{
  if (depth_ == 0)
  {
    if (isXmlSpace(s_[pos_]))
    {
      ++pos_;
      return;
    }
    fail(root_started_ ? "Extra content at the end of the document" : "Start tag expected, '<' not found", pos_);
  }
  while (pos_ < s_.size() && s_[pos_] != '<')
  {
    const char c = s_[pos_];
    if (c == '&')
    {
      pos_ = reference(pos_, false);
      continue;
    }
    if (c == ']' && s_.compare(pos_, 3, "]]>") == 0)
      fail("Sequence ']]>' not allowed in content", pos_);
    ++pos_;
  }
}

void PreScan::run()
{
  while (pos_ < s_.size())
  {
    if (s_[pos_] != '<')
    {
      text();
      continue;
    }
    if (startsWith("<!--"))
      comment();
    else if (startsWith("<![CDATA["))
      cdata();
    else if (startsWith("<!DOCTYPE") && !root_started_)  // after the root: a syntax error, as libxml2
      throw MapError("DOCTYPE/DTD is not allowed in osmAG files (entities are never expanded)", path_, 1,
                     "<!DOCTYPE>");
    else if (startsWith("<!"))
      fail("StartTag: invalid element name", pos_ + 1);
    else if (startsWith("<?"))
      pi();
    else if (startsWith("</"))
      endTag();
    else
      startTag();
  }
  flushTo(s_.size(), s_.size());
  if (!root_started_)
    fail("Start tag expected, '<' not found", s_.size());
  if (!open_.empty())
    fail("Premature end of data in tag " + open_.back().first + " line " + std::to_string(open_.back().second),
         s_.size());
}

}  // namespace detail
}  // namespace osmag
