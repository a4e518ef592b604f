// Private to src/lib/map (not installed): the parsed XML document as the map loader reads it, flat and cheap to
// build (about 1.2 M elements and 2.5 M attributes for a 50,000-room map): every element and attribute is a fixed
// size record in one of two vectors, names and values are views of the parsed text, and only values that needed
// decoding (references, white space normalisation) or namespace resolution are copied, into the document's arena.
// parseXml (xml_io.h) builds it; PreScan (xml_prescan.h) fills it, resolveNamespaces (xml_namespaces.cpp) rewrites
// namespaced names as lxml spells them.
//
// The views point into the text given to parseXml: keep that string alive (and unchanged) while the document is used.
#ifndef OSMAG_LLM_MAP_XML_DOC_H
#define OSMAG_LLM_MAP_XML_DOC_H

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace osmag
{
namespace detail
{

/// A view of characters (C++14 has no std::string_view): into the parsed text or the XmlDoc's arena.
struct StrRef
{
  const char* data = nullptr;
  size_t size = 0;

  StrRef() = default;
  StrRef(const char* d, size_t n) : data(d), size(n) {}

  std::string str() const { return std::string(data, size); }
  bool empty() const { return size == 0; }
  char operator[](size_t i) const { return data[i]; }
  /// Equal to the string literal `lit`.
  template <size_t N>
  bool is(const char (&lit)[N]) const
  {
    return size == N - 1 && std::memcmp(data, lit, N - 1) == 0;
  }
  bool equals(const char* s, size_t n) const { return size == n && (n == 0 || std::memcmp(data, s, n) == 0); }
  bool operator==(const StrRef& o) const { return equals(o.data, o.size); }
  bool operator!=(const StrRef& o) const { return !equals(o.data, o.size); }
  bool operator==(const std::string& o) const { return equals(o.data(), o.size()); }
  bool operator!=(const std::string& o) const { return !equals(o.data(), o.size()); }
};

struct XmlAttr
{
  StrRef name;   ///< without xmlns declarations, namespaced as lxml ("{uri}name")
  StrRef value;  ///< decoded: references replaced, literal white space normalised as XML requires
};

struct XmlElem
{
  StrRef name;  ///< lxml's tag: "name" or "{namespace uri}name"
  int line = 0;  ///< the line of the end of the start tag (libxml2's sourceline)
  uint32_t attr_begin = 0;  ///< this element's attributes: XmlDoc::attrs_[attr_begin, attr_end)
  uint32_t attr_end = 0;
  int first_child = -1;   ///< index into XmlDoc::elems_, -1 when none
  int next_sibling = -1;  ///< index into XmlDoc::elems_, -1 when none
};

class XmlDoc
{
public:
  /// The child elements of an element, in document order (a range for range-for).
  class Children
  {
  public:
    class iterator
    {
    public:
      iterator(const std::vector<XmlElem>* e, int i) : elems_(e), i_(i) {}
      const XmlElem& operator*() const { return (*elems_)[static_cast<size_t>(i_)]; }
      const XmlElem* operator->() const { return &(*elems_)[static_cast<size_t>(i_)]; }
      iterator& operator++()
      {
        i_ = (*elems_)[static_cast<size_t>(i_)].next_sibling;
        return *this;
      }
      bool operator!=(const iterator& o) const { return i_ != o.i_; }
      int index() const { return i_; }

    private:
      const std::vector<XmlElem>* elems_;
      int i_;
    };
    Children(const std::vector<XmlElem>* e, int first) : elems_(e), first_(first) {}
    iterator begin() const { return iterator(elems_, first_); }
    iterator end() const { return iterator(elems_, -1); }

  private:
    const std::vector<XmlElem>* elems_;
    int first_;
  };

  XmlDoc() = default;
  XmlDoc(XmlDoc&&) = default;
  XmlDoc& operator=(XmlDoc&&) = default;
  XmlDoc(const XmlDoc&) = delete;  // the arena views would point into the original
  XmlDoc& operator=(const XmlDoc&) = delete;

  /// The root element (the document's first element; parseXml guarantees there is one).
  const XmlElem& root() const { return elems_.front(); }
  const XmlElem& elem(int i) const { return elems_[static_cast<size_t>(i)]; }
  Children children(const XmlElem& e) const { return Children(&elems_, e.first_child); }
  const XmlAttr* attrsBegin(const XmlElem& e) const { return attrs_.data() + e.attr_begin; }
  const XmlAttr* attrsEnd(const XmlElem& e) const { return attrs_.data() + e.attr_end; }
  /// The value of attribute `key` of `e`, or nullptr.
  const StrRef* get(const XmlElem& e, const char* key) const
  {
    const size_t n = std::strlen(key);
    for (uint32_t i = e.attr_begin; i < e.attr_end; ++i)
      if (attrs_[i].name.equals(key, n))
        return &attrs_[i].value;
    return nullptr;
  }

  /// A copy of s[0, n) in the arena (stable for the document's life).
  StrRef store(const char* s, size_t n);
  StrRef store(const std::string& s) { return store(s.data(), s.size()); }
  /// Takes the text the views are to point into when it is not the caller's (a converted encoding).
  const std::string& keepText(std::string text);

  std::vector<XmlElem> elems_;  ///< document order (pre-order): elems_[0] is the root
  std::vector<XmlAttr> attrs_;  ///< per element, in document order

private:
  std::vector<std::unique_ptr<char[]>> chunks_;
  size_t chunk_used_ = 0;
  size_t chunk_size_ = 0;
  std::unique_ptr<std::string> text_;
};

}  // namespace detail
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_XML_DOC_H
