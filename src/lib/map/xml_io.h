// Internal: safe reading of OSM XML.  tinyxml2 builds the tree; a lexical pre-scan makes the accepted language
// that of lxml/libxml2 as used by the Python model (src/osmag_llm/map/xml_io.py): DOCTYPE refused, entities never
// expanded (only the five predefined ones and character references), invalid characters / UTF-8 refused, one root
// element, attribute white space normalised as XML requires, namespaces resolved like lxml ("{uri}name"), and
// element lines taken at the end of the start tag (libxml2's sourceline).
#ifndef OSMAG_LLM_MAP_XML_IO_H
#define OSMAG_LLM_MAP_XML_IO_H

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace osmag
{
namespace detail
{

struct XmlElement
{
  std::string name;  ///< lxml's tag: "name" or "{namespace uri}name"
  std::vector<std::pair<std::string, std::string>> attrs;  ///< without xmlns declarations, namespaced as lxml
  int line = 0;
  std::vector<XmlElement> children;  ///< child elements only

  /// The attribute's value, or nullptr.
  const std::string* get(const char* key) const;
};

/// Parse a whole document (the bytes of a file).  Throws MapError with `path`.
XmlElement parseXml(const std::string& data, const std::string& path);
/// Read a file, refusing it when over max_bytes.  Throws MapError.
std::string readFileLimited(const std::string& path, std::size_t max_bytes);

constexpr int kMaxElementDepth = 64;  ///< deeper documents are refused (libxml2: 256, tinyxml2: 100; OSM: 3)

}  // namespace detail
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_XML_IO_H
