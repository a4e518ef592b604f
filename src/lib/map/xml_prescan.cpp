// The tokenizer of OSM XML (class PreScan, declared in xml_prescan.h) and its character helpers: validates the
// document with the messages of lxml/libxml2 as the Python model uses it (src/osmag_llm/map/xml_io.py) and builds
// the flat XmlDoc.  parseXml (xml_io.cpp) runs it.
#include "xml_prescan.h"

#include <cstring>


#include "xml_io.h"

namespace osmag
{
namespace detail
{

namespace
{

bool validXmlChar(unsigned long v)
{
  return v == 0x9 || v == 0xA || v == 0xD || (v >= 0x20 && v <= 0xD7FF) || (v >= 0xE000 && v <= 0xFFFD) ||
         (v >= 0x10000 && v <= 0x10FFFF);
}

}  // namespace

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
    if (in_attr)
      appendUtf8(&val_, v);  // as written: a referenced tab or line break is not normalised
    return p;  // in text content, which the model never reads: validated only
  }
  const size_t e = readName(p);
  if (e == p)
    fail("xmlParseEntityRef: no name", p);
  const std::string name = s_.substr(p, e - p);
  if (e >= s_.size() || s_[e] != ';')
    fail("EntityRef: expecting ';'", e);
  if (name != "amp" && name != "lt" && name != "gt" && name != "quot" && name != "apos")
    fail("Entity '" + name + "' not defined", e + 1);
  if (in_attr)
    val_ += name[0] == 'a' ? (name[1] == 'm' ? '&' : '\'') : name[0] == 'l' ? '<' : name[0] == 'g' ? '>' : '"';
  return e + 1;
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
  pos_ = end + 2;  // not kept: the model reads elements only
}

void PreScan::endTag()
{
  const size_t n0 = pos_ + 2;
  const size_t n1 = readName(n0);
  if (n1 == n0)
    fail("StartTag: invalid element name", n0);
  const StrRef name(s_.data() + n0, n1 - n0);
  const size_t p = skipSpace(n1);
  if (p >= s_.size() || s_[p] != '>')
    fail("expected '>'", p);
  if (open_.empty())
    fail("StartTag: invalid element name", pos_ + 1);
  const XmlElem& open = doc_->elem(open_.back().elem);
  if (open.name != name)
    fail("Opening and ending tag mismatch: " + open.name.str() + " line " + std::to_string(open.line) + " and " +
             name.str(),
         p);
  open_.pop_back();
  --depth_;
  if (depth_ == 0)
    root_done_ = true;
  pos_ = p + 1;
}

void PreScan::appendLiteral(size_t b, size_t e)
{
  // XML's attribute value normalisation of literal white space: each tab and line break becomes a space, after
  // XML's line-end normalisation (libxml2's): CR LF and a lone CR are one line break, LF CR two.  A run ends before
  // a reference or the closing quote, so a CR LF pair never spans two runs.
  for (size_t k = b; k < e; ++k)
  {
    const char c = s_[k];
    if (c == '\r' || c == '\n')
    {
      if (c == '\r' && k + 1 < e && s_[k + 1] == '\n')
        ++k;
      val_ += ' ';
    }
    else
    {
      val_ += c == '\t' ? ' ' : c;
    }
  }
}

bool PreScan::seenAttr(size_t first, const StrRef& name)
{
  const std::vector<XmlAttr>& attrs = doc_->attrs_;
  const size_t n = attrs.size() - first;
  if (n < 16)
  {
    for (size_t i = first; i < attrs.size(); ++i)
      if (attrs[i].name == name)
        return true;
    return false;
  }
  if (n == 16)  // many attributes: a set from here on, not a quadratic scan
  {
    seen_.clear();
    for (size_t i = first; i < attrs.size(); ++i)
      seen_.insert(attrs[i].name.str());
  }
  return !seen_.insert(name.str()).second;
}

void PreScan::startTag()
{
  if (root_done_)
    fail("Extra content at the end of the document", pos_);
  const size_t n0 = pos_ + 1;
  const size_t n1 = readName(n0);
  if (n1 == n0)
    fail("StartTag: invalid element name", n0);
  const StrRef name(s_.data() + n0, n1 - n0);
  if (std::memchr(name.data, ':', name.size))
    needs_namespaces_ = true;
  std::vector<XmlAttr>& attrs = doc_->attrs_;
  const size_t first_attr = attrs.size();
  size_t p = n1;
  bool empty = false;
  while (true)
  {
    const size_t q = skipSpace(p);
    if (q >= s_.size())
      fail("Couldn't find end of Start Tag " + name.str(), q);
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
      fail("Couldn't find end of Start Tag " + name.str(), q);
    }
    if (q == p)
      fail("attributes construct error", q);
    const size_t a1 = readName(q);
    if (a1 == q)
      fail("error parsing attribute name", q);
    const StrRef attr(s_.data() + q, a1 - q);
    size_t r = skipSpace(a1);
    if (r >= s_.size() || s_[r] != '=')
      fail("Specification mandates value for attribute " + attr.str(), r);
    r = skipSpace(r + 1);
    if (r >= s_.size() || (s_[r] != '"' && s_[r] != '\''))
      fail("AttValue: \" or ' expected", r);
    const char quote = s_[r];
    ++r;
    const size_t v0 = r;
    size_t lit = r;       // start of the literal run not yet in val_
    bool decoded = false;  // val_ holds the value (a reference or white space to normalise was met)
    while (true)
    {
      while (!charIs(s_[r], kAttrStop))  // s_[s_.size()] is NUL, a stop
        ++r;
      if (r >= s_.size())
        fail("AttValue: ' expected", r);
      const char c = s_[r];
      if (c == quote)
        break;
      if (c == '<')
        fail("Unescaped '<' not allowed in attributes values", r);
      if (c == '&')
      {
        if (!decoded)
          val_.clear();
        decoded = true;
        appendLiteral(lit, r);
        r = reference(r, true);
        lit = r;
        continue;
      }
      if (c == '\t' || c == '\n' || c == '\r')
      {
        if (!decoded)
          val_.clear();
        decoded = true;
      }
      ++r;
    }
    if (r - v0 > kMaxAttrValueBytes)
      fail("AttValue length too long", v0);
    if (seenAttr(first_attr, attr))
      fail("Attribute " + attr.str() + " redefined", r);
    XmlAttr a;
    a.name = attr;
    if (decoded)
    {
      appendLiteral(lit, r);
      a.value = doc_->store(val_);
    }
    else
    {
      a.value = StrRef(s_.data() + v0, r - v0);
    }
    if (attr.is("xmlns") || std::memchr(attr.data, ':', attr.size))
      needs_namespaces_ = true;
    attrs.push_back(a);
    p = r + 1;
  }
  const int line = lineAt(p - 1);
  const int idx = static_cast<int>(doc_->elems_.size());
  XmlElem el;
  el.name = name;
  el.line = line;
  el.attr_begin = static_cast<uint32_t>(first_attr);
  el.attr_end = static_cast<uint32_t>(attrs.size());
  doc_->elems_.push_back(el);
  if (!open_.empty())
  {
    Open& parent = open_.back();
    if (parent.last_child < 0)
      doc_->elems_[static_cast<size_t>(parent.elem)].first_child = idx;
    else
      doc_->elems_[static_cast<size_t>(parent.last_child)].next_sibling = idx;
    parent.last_child = idx;
  }
  root_started_ = true;
  if (!empty)
  {
    ++depth_;
    if (depth_ > kMaxElementDepth)
      fail("Excessive depth in document: 256 (osmAG maps need 3)", p - 1);
    open_.push_back(Open{ idx, -1 });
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
    while (!charIs(s_[pos_], kTextStop))  // s_[s_.size()] is NUL, a stop
      ++pos_;
    if (pos_ >= s_.size() || s_[pos_] == '<')
      break;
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
    const char next = s_[pos_ + 1];  // '\0' at the end (std::string's terminator)
    if (next != '!' && next != '?' && next != '/')
      startTag();  // the common case first; the tests below are in libxml2's order
    else if (startsWith("<!--"))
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
    else
      endTag();
  }
  if (!root_started_)
    fail("Start tag expected, '<' not found", s_.size());
  if (!open_.empty())
  {
    const XmlElem& open = doc_->elem(open_.back().elem);
    fail("Premature end of data in tag " + open.name.str() + " line " + std::to_string(open.line), s_.size());
  }
}

}  // namespace detail
}  // namespace osmag
