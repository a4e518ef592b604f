// Private to src/lib/map (not installed): namespace resolution of a parsed document, as lxml does it.
#ifndef OSMAG_LLM_MAP_XML_NAMESPACES_H
#define OSMAG_LLM_MAP_XML_NAMESPACES_H

#include <string>

#include "xml_doc.h"

namespace osmag
{
namespace detail
{

/// Rewrites element and attribute names as lxml spells them ("{uri}local" for namespaced ones, namespace
/// declarations dropped from the attributes), in document order; refuses undefined prefixes, names that are not
/// QNames and the reserved prefixes' misuse with libxml2's messages.  Throws MapError with `path`.
void resolveNamespaces(XmlDoc* doc, const std::string& path);

}  // namespace detail
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_XML_NAMESPACES_H
