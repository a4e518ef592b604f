// Namespace resolution of a parsed document (xml_namespaces.h): the names of lxml, with libxml2's messages.
// parseXml (xml_io.cpp) runs it after the whole document was tokenized, only when a name has a ':' or an element
// has an xmlns attribute (elsewhere it would change nothing).
#include "xml_namespaces.h"

#include <cstring>
#include <utility>
#include <vector>

#include "osmag_llm/map/errors.h"
#include "xml_prescan.h"

namespace osmag
{
namespace detail
{
namespace
{

const char* const kXmlUri = "http://www.w3.org/XML/1998/namespace";

class Resolver
{
public:
  Resolver(XmlDoc* doc, const std::string& path) : doc_(doc), path_(path) {}

  void resolve(int idx)
  {
    XmlElem& el = doc_->elems_[static_cast<size_t>(idx)];
    std::vector<XmlAttr>& attrs = doc_->attrs_;
    const int line = el.line;
    const size_t mark = ns_.size();
    bool prefixed_attr = false;
    for (uint32_t i = el.attr_begin; i < el.attr_end; ++i)
    {
      const std::string n = attrs[i].name.str();
      if (n == "xmlns")
      {
        ns_.emplace_back(std::string(), attrs[i].value.str());
      }
      else if (n.compare(0, 6, "xmlns:") == 0)
      {
        std::string xp, xl;
        split(n, &xp, &xl, line);  // "xmlns:" / "xmlns:a:b" are not QNames
        const std::string uri = attrs[i].value.str();
        if (uri.empty())
          throw MapError(std::string(kNotWellFormed) + n + ": Empty XML namespace is not allowed", path_, line);
        if (xl == "xmlns")
          throw MapError(std::string(kNotWellFormed) + "redefinition of the xmlns prefix is forbidden", path_, line);
        if (xl == "xml" && uri != kXmlUri)
          throw MapError(std::string(kNotWellFormed) + "xml namespace prefix mapped to wrong URI", path_, line);
        ns_.emplace_back(xl, uri);
      }
      else if (n.find(':') != std::string::npos)
      {
        prefixed_attr = true;
      }
    }
    const std::string raw = el.name.str();
    std::string prefix, local;
    if (split(raw, &prefix, &local, line))
    {
      const std::string* uri = lookup(prefix);
      if (!uri || uri->empty())
        throw MapError(std::string(kNotWellFormed) + "Namespace prefix " + prefix + " on " + local +
                           " is not defined",
                       path_, line);
      el.name = doc_->store("{" + *uri + "}" + local);
    }
    else
    {
      const std::string* uri = lookup("");
      if (uri && !uri->empty())
        el.name = doc_->store("{" + *uri + "}" + local);
    }
    // the attributes without the namespace declarations, compacted in place (w <= i)
    uint32_t w = el.attr_begin;
    for (uint32_t i = el.attr_begin; i < el.attr_end; ++i)
    {
      const XmlAttr a = attrs[i];
      const std::string n = a.name.str();
      if (n == "xmlns" || n.compare(0, 6, "xmlns:") == 0)
        continue;
      if (!prefixed_attr || n.find(':') == std::string::npos)
      {
        attrs[w++] = a;
        continue;
      }
      std::string aprefix, alocal;
      split(n, &aprefix, &alocal, line);
      const std::string* uri = lookup(aprefix);
      if (!uri || uri->empty())
        throw MapError(std::string(kNotWellFormed) + "Namespace prefix " + aprefix + " for " + alocal + " on " +
                           local + " is not defined",
                       path_, line);
      const std::string full = "{" + *uri + "}" + alocal;
      for (uint32_t k = el.attr_begin; k < w; ++k)
        if (attrs[k].name == full)
          throw MapError(std::string(kNotWellFormed) + "Namespaced Attribute " + alocal + " in '" + *uri +
                             "' redefined",
                         path_, line);
      attrs[w++] = XmlAttr{ doc_->store(full), a.value };
    }
    el.attr_end = w;
    for (int c = el.first_child; c >= 0; c = doc_->elems_[static_cast<size_t>(c)].next_sibling)
      resolve(c);
    ns_.resize(mark);
  }

private:
  const std::string* lookup(const std::string& prefix) const
  {
    for (size_t i = ns_.size(); i-- > 0;)
      if (ns_[i].first == prefix)
        return &ns_[i].second;
    static const std::string kXml = kXmlUri;
    return prefix == "xml" ? &kXml : nullptr;
  }

  bool split(const std::string& raw, std::string* prefix, std::string* local, int line)
  {
    const size_t c = raw.find(':');
    if (c == std::string::npos)
    {
      *local = raw;
      return false;
    }
    *prefix = raw.substr(0, c);
    *local = raw.substr(c + 1);
    if (prefix->empty() || local->empty() || local->find(':') != std::string::npos)
      throw MapError(std::string(kNotWellFormed) + "Failed to parse QName '" + raw + "'", path_, line);
    return true;
  }

  XmlDoc* doc_;
  const std::string& path_;
  std::vector<std::pair<std::string, std::string>> ns_;
};

}  // namespace

void resolveNamespaces(XmlDoc* doc, const std::string& path)
{
  if (!doc->elems_.empty())
    Resolver(doc, path).resolve(0);
}

}  // namespace detail
}  // namespace osmag
