// Internal: safe reading of OSM XML into the flat XmlDoc (xml_doc.h).  The accepted language is that of lxml/libxml2
// as used by the Python model (src/osmag_llm/map/xml_io.py): DOCTYPE refused, entities never expanded (only the five
// predefined ones and character references), invalid characters / UTF-8 refused, one root element, attribute white
// space normalised as XML requires, namespaces resolved like lxml ("{uri}name"), and element lines taken at the end
// of the start tag (libxml2's sourceline).  The tokenizer is PreScan (xml_prescan.h).
#ifndef OSMAG_LLM_MAP_XML_IO_H
#define OSMAG_LLM_MAP_XML_IO_H

#include <string>

#include "xml_doc.h"

namespace osmag
{
namespace detail
{

/// Parse a whole document (the bytes of a file).  Throws MapError with `path`.  The document's names and values
/// point into `data` (or into a converted copy the document keeps): `data` must outlive it.
XmlDoc parseXml(const std::string& data, const std::string& path);
XmlDoc parseXml(std::string&& data, const std::string& path) = delete;  // a temporary would leave the views dangling
/// Read a file, refusing it when over max_bytes.  Throws MapError.
std::string readFileLimited(const std::string& path, std::size_t max_bytes);

}  // namespace detail
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_XML_IO_H
