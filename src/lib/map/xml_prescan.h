// Private to src/lib/map (not installed): the lexical pre-scan of OSM XML that parseXml (xml_io.cpp) runs before
// tinyxml2, so that the accepted language is that of lxml/libxml2 as src/osmag_llm/map/xml_io.py uses it (Python
// needs no separate pass): references, comments, CDATA, PIs, tags and attributes checked with libxml2's messages,
// and attribute values rewritten for tinyxml2 (decodeAttr undoes the escapes).
#ifndef OSMAG_LLM_MAP_XML_PRESCAN_H
#define OSMAG_LLM_MAP_XML_PRESCAN_H

#include <cstddef>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "osmag_llm/map/errors.h"

namespace osmag
{
namespace detail
{

const char* const kNotWellFormed = "not well-formed XML: ";

/// Undo the pre-scan's escapes in an attribute value after XML's white-space normalisation of literal ones.
std::string decodeAttr(const char* v);

inline bool isXmlSpace(char c)
{
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

inline bool isNameStart(char c)
{
  const unsigned char u = static_cast<unsigned char>(c);
  return u >= 0x80 || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':';
}

inline bool isNameChar(char c)
{
  return isNameStart(c) || (c >= '0' && c <= '9') || c == '.' || c == '-';
}

void appendUtf8(std::string* out, unsigned long cp);

/// Tokenizes the document once: validates what tinyxml2 lets through, records the line of every start tag's end
/// (document order) and writes the text tinyxml2 is to parse (attribute white space normalised, character
/// references replaced by their characters or a canonical form tinyxml2 decodes exactly).
class PreScan
{
public:
  PreScan(const std::string& s, size_t start, const std::string& path) : s_(s), pos_(start), path_(path)
  {
    out_.reserve(s.size() + 16);
    out_.append(s, 0, start);
    copied_ = start;
  }

  void run();

  std::string out_;
  std::vector<int> start_lines_;

private:
  const std::string& s_;
  size_t pos_;
  const std::string& path_;
  size_t copied_;
  size_t line_pos_ = 0;
  int line_ = 1;
  int depth_ = 0;
  bool root_started_ = false;
  bool root_done_ = false;
  std::vector<std::pair<std::string, int>> open_;  // name, line

  int lineAt(size_t p)
  {
    if (p < line_pos_)
    {
      line_pos_ = 0;
      line_ = 1;
    }
    const size_t end = p < s_.size() ? p : s_.size();
    for (size_t i = line_pos_; i < end; ++i)
      if (s_[i] == '\n')
        ++line_;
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

  /// Copy s_[copied_, upto) to out_ and continue after `resume`.
  void flushTo(size_t upto, size_t resume)
  {
    out_.append(s_, copied_, upto - copied_);
    copied_ = resume;
  }

  size_t readName(size_t p) const
  {
    if (p >= s_.size() || !isNameStart(s_[p]))
      return p;
    ++p;
    while (p < s_.size() && isNameChar(s_[p]))
      ++p;
    return p;
  }

  size_t skipSpace(size_t p) const
  {
    while (p < s_.size() && isXmlSpace(s_[p]))
      ++p;
    return p;
  }

  /// A reference at s_[p] == '&': validates it, writes its replacement, returns the position after it.
  size_t reference(size_t p, bool in_attr);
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
