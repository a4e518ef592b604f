// Private to src/lib/map (not installed): the tokenizer of OSM XML that parseXml (xml_io.cpp) runs: it checks the
// document so that the accepted language is that of lxml/libxml2 as src/osmag_llm/map/xml_io.py uses it
// (references, comments, CDATA, PIs, tags and attributes, with libxml2's messages) and builds the flat XmlDoc
// (xml_doc.h) as it goes: attribute values decoded (references replaced, literal white space normalised).
#ifndef OSMAG_LLM_MAP_XML_PRESCAN_H
#define OSMAG_LLM_MAP_XML_PRESCAN_H

#include <cstddef>
#include <cstring>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "osmag_llm/map/errors.h"
#include "xml_doc.h"

namespace osmag
{
namespace detail
{

const char* const kNotWellFormed = "not well-formed XML: ";

// libxml2's limits without XML_PARSE_HUGE (as lxml reads the Python model's files), so that both models refuse the
// same documents: 257 nested elements ("Excessive depth in document: 256"), names of 50,000 bytes, attribute
// values of 10,000,000 bytes. (libxml2 also refuses a start tag that reaches about 10 MB into its input buffer,
// "Huge input lookup"; the C++ reader does not model that.)
constexpr int kMaxElementDepth = 257;
constexpr size_t kMaxNameLength = 50000;
constexpr size_t kMaxAttrValueBytes = 10000000;

/// Character classes of the tokenizer, one table lookup per byte.
enum CharClass : unsigned char
{
  kNameStart = 1,   ///< may start a name: a letter, '_', ':' or any byte of a multi-byte UTF-8 character
  kNameChar = 2,    ///< may follow in a name: those, digits, '.', '-'
  kXmlSpace = 4,    ///< ' ', tab, line feed, carriage return
  kAttrStop = 8,    ///< ends a literal run of an attribute value: quotes, '<', '&', tab, line breaks, NUL
  kTextStop = 16,   ///< ends a run of character data: '<', '&', ']', NUL
};

struct CharTable
{
  unsigned char cls[256];
};

constexpr CharTable makeCharTable()
{
  CharTable t{};
  for (int c = 0; c < 256; ++c)
  {
    const bool start = c >= 0x80 || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':';
    const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r';
    int f = 0;
    if (start)
      f |= kNameStart | kNameChar;
    if ((c >= '0' && c <= '9') || c == '.' || c == '-')
      f |= kNameChar;
    if (space)
      f |= kXmlSpace;
    if (c == '"' || c == '\'' || c == '<' || c == '&' || c == 0 || (space && c != ' '))
      f |= kAttrStop;
    if (c == '<' || c == '&' || c == ']' || c == 0)
      f |= kTextStop;
    t.cls[c] = static_cast<unsigned char>(f);
  }
  return t;
}

constexpr CharTable kCharTable = makeCharTable();

inline bool charIs(char c, CharClass cls)
{
  return (kCharTable.cls[static_cast<unsigned char>(c)] & cls) != 0;
}

inline bool isXmlSpace(char c)
{
  return charIs(c, kXmlSpace);
}

inline bool isNameStart(char c)
{
  return charIs(c, kNameStart);
}

inline bool isNameChar(char c)
{
  return charIs(c, kNameChar);
}

void appendUtf8(std::string* out, unsigned long cp);

/// Tokenizes the document once: validates it, records every element (with the line of its start tag's end) and
/// attribute in `doc`, and notes whether any name needs namespace resolution (a ':' or an xmlns attribute).
class PreScan
{
public:
  PreScan(const std::string& s, size_t start, const std::string& path, XmlDoc* doc)
    : s_(s), pos_(start), path_(path), doc_(doc)
  {
  }

  void run();

  bool needs_namespaces_ = false;  ///< a name with ':' or an attribute xmlns: resolveNamespaces has work to do

private:
  struct Open
  {
    int elem;
    int last_child;
  };

  const std::string& s_;
  size_t pos_;
  const std::string& path_;
  XmlDoc* doc_;
  size_t line_pos_ = 0;
  int line_ = 1;
  int depth_ = 0;
  bool root_started_ = false;
  bool root_done_ = false;
  std::vector<Open> open_;  // the open elements, innermost last
  std::string val_;         // an attribute value being decoded
  std::unordered_set<std::string> seen_;  // attribute names of a start tag with many attributes

  int lineAt(size_t p)
  {
    if (p < line_pos_)
    {
      line_pos_ = 0;
      line_ = 1;
    }
    const size_t end = p < s_.size() ? p : s_.size();
    const char* b = s_.data() + line_pos_;
    const char* const e = s_.data() + end;
    while ((b = static_cast<const char*>(std::memchr(b, '\n', static_cast<size_t>(e - b)))) != nullptr)
    {
      ++line_;
      ++b;
    }
    line_pos_ = end;
    return line_;
  }

  [[noreturn]] void fail(const std::string& msg, size_t at)
  {
    throw MapError(kNotWellFormed + msg, path_, lineAt(at));
  }

  bool startsWith(const char* lit) const
  {
    return s_.compare(pos_, std::strlen(lit), lit) == 0;
  }

  size_t readName(size_t p)
  {
    if (p >= s_.size() || !isNameStart(s_[p]))
      return p;
    const size_t start = p++;
    while (p < s_.size() && isNameChar(s_[p]))
      ++p;
    if (p - start > kMaxNameLength)
      fail("Name too long: NCName", start);
    return p;
  }

  size_t skipSpace(size_t p) const
  {
    while (p < s_.size() && isXmlSpace(s_[p]))
      ++p;
    return p;
  }

  /// A reference at s_[p] == '&': validates it, appends its character to val_ when in_attr, returns the position
  /// after it.
  size_t reference(size_t p, bool in_attr);
  /// Appends the literal attribute text s_[b, e) to val_, white space normalised (see xml_prescan.cpp).
  void appendLiteral(size_t b, size_t e);
  /// Attribute `name` already seen among this element's attributes doc_->attrs_[first, end)?
  bool seenAttr(size_t first, const StrRef& name);
  void comment();
  void cdata();
  void pi();
  void endTag();
  void startTag();
  void text();
};

}  // namespace detail
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_XML_PRESCAN_H
