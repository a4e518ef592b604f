// Observations overlay merged into a map (include/osmag_llm/map/observations.h; the Python model does the same in
// src/osmag_llm/map/observations.py, merge_tree).
#include "osmag_llm/map/observations.h"

#include <sys/stat.h>

#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "osmag_llm/map/errors.h"
#include "xml_io.h"

namespace osmag
{
namespace
{

std::string escapeAttr(const std::string& s)
{
  std::string out;
  out.reserve(s.size());
  for (char c : s)
  {
    switch (c)
    {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      case '\t': out += "&#9;"; break;
      default: out += c;
    }
  }
  return out;
}

/// Writes "<name attr=..." of an element.  Element names of the parsed tree are lxml's ("{uri}name" for namespaced
/// ones); OSM files have none, and a namespaced element cannot be written back faithfully, so it is refused.
std::string writeStartTag(std::ostringstream& os, const detail::XmlDoc& doc, const detail::XmlElem& e,
                          const std::string& path)
{
  const std::string name = e.name.str();
  if (!name.empty() && name[0] == '{')
    throw MapError("namespaced element " + name + " cannot be merged", path, e.line);
  os << '<' << name;
  for (const detail::XmlAttr* a = doc.attrsBegin(e); a != doc.attrsEnd(e); ++a)
  {
    const std::string key = a->name.str();
    if (!key.empty() && key[0] == '{')
      throw MapError("namespaced attribute " + key + " cannot be merged", path, e.line, "<" + name + ">");
    os << ' ' << key << "=\"" << escapeAttr(a->value.str()) << '"';
  }
  return name;
}

/// Writes an element, one line per start and end tag (values with line breaks are escaped), and appends each line's
/// origin (`second`: the element is the observations'; its line there) to `lines` when given.
void writeElement(std::ostringstream& os, const detail::XmlDoc& doc, const detail::XmlElem& e, const std::string& path,
                  bool second, std::vector<MergedLine>* lines)
{
  const std::string name = writeStartTag(os, doc, e, path);
  if (lines)
    lines->push_back(MergedLine{ second, e.line });
  if (e.first_child < 0)
  {
    os << "/>\n";
    return;
  }
  os << ">\n";
  for (const detail::XmlElem& c : doc.children(e))
    writeElement(os, doc, c, path, second, lines);
  os << "</" << name << ">\n";
  if (lines)
    lines->push_back(MergedLine{ second, e.line });
}

/// True for a map <node> that is an object or a viewpoint (what an observation may replace).
bool isSemanticNode(const detail::XmlDoc& doc, const detail::XmlElem& node)
{
  for (const detail::XmlElem& t : doc.children(node))
  {
    const detail::StrRef* k = t.name.is("tag") ? doc.get(t, "k") : nullptr;
    if (k != nullptr && (k->is("semantic_osmAG:object_name") || k->is("semantic_osmAG:observed_object")))
      return true;
  }
  return false;
}

/// A child of the merged root: an element of the map's or of the observations' document.
struct Child
{
  const detail::XmlDoc* doc;
  const detail::XmlElem* el;
};

}  // namespace

std::string mergeObservationsXml(const std::string& map_xml, const std::string& obs_xml, const std::string& map_path,
                                 const std::string& obs_path, std::vector<MergedLine>* lines)
{
  if (lines)
    lines->clear();
  const detail::XmlDoc map_doc = detail::parseXml(map_xml, map_path);
  const detail::XmlDoc obs = detail::parseXml(obs_xml, obs_path);
  if (!obs.root().name.is("osm"))
    throw MapError("not an observations file (root <" + obs.root().name.str() + ">, expected <osm>)", obs_path,
                   obs.root().line);
  const detail::XmlElem& root = map_doc.root();
  std::vector<Child> children;
  for (const detail::XmlElem& c : map_doc.children(root))
    children.push_back(Child{ &map_doc, &c });
  std::map<std::string, size_t> by_id;
  int last_node = -1;
  for (size_t i = 0; i < children.size(); ++i)
  {
    const detail::XmlElem& c = *children[i].el;
    if (!c.name.is("node"))
      continue;
    last_node = static_cast<int>(i);
    const detail::StrRef* id = map_doc.get(c, "id");
    if (id != nullptr)
      by_id.emplace(id->str(), i);
  }
  std::set<std::string> obs_ids;
  std::vector<Child> added;
  for (const detail::XmlElem& n : obs.children(obs.root()))
  {
    const detail::StrRef* id_ref = obs.get(n, "id");
    if (!n.name.is("node") || id_ref == nullptr || id_ref->empty())
      throw MapError("an observations file holds only <node id=...> elements", obs_path, n.line,
                     "<" + n.name.str() + ">");
    const std::string id = id_ref->str();
    if (!obs_ids.insert(id).second)
      throw MapError("duplicate node id (one observation per node)", obs_path, n.line, "<node id=" + id + ">");
    auto it = by_id.find(id);
    if (it != by_id.end())
    {
      if (!isSemanticNode(*children[it->second].doc, *children[it->second].el))
        throw MapError("node " + id + " of the map is no object or viewpoint (an area vertex or the root): an "
                       "observation may replace only those", obs_path, n.line, "<node id=" + id + ">");
      children[it->second] = Child{ &obs, &n };
      continue;
    }
    added.push_back(Child{ &obs, &n });
  }
  // new nodes after the map's last node, in file order (so ways stay after nodes)
  children.insert(children.begin() + static_cast<std::ptrdiff_t>(last_node + 1), added.begin(), added.end());
  std::ostringstream os;
  os << "<?xml version='1.0' encoding='UTF-8'?>\n";
  if (lines)
    lines->push_back(MergedLine{ false, 0 });
  // the root as writeElement writes it, with the merged children
  const std::string name = writeStartTag(os, map_doc, root, map_path);
  if (lines)
    lines->push_back(MergedLine{ false, root.line });
  if (children.empty())
  {
    os << "/>\n";
  }
  else
  {
    os << ">\n";
    for (const Child& c : children)
      writeElement(os, *c.doc, *c.el, map_path, c.doc == &obs, lines);
    os << "</" << name << ">\n";
    if (lines)
      lines->push_back(MergedLine{ false, root.line });
  }
  return os.str();
}

Map loadMapWithObservations(const std::string& map_path, const std::string& obs_path, const LoadOptions& options)
{
  struct stat st;
  if (obs_path.empty() || ::stat(obs_path.c_str(), &st) != 0)
    return loadMap(map_path, options);
  const std::string map_xml = detail::readFileLimited(map_path, options.max_bytes);
  const std::string obs_xml = detail::readFileLimited(obs_path, options.max_bytes);
  std::vector<MergedLine> lines;
  const std::string merged = mergeObservationsXml(map_xml, obs_xml, map_path, obs_path, &lines);
  // a line of the merged text -> its line in its own file, and whether that file is the observations
  auto where = [&lines](int line) {
    return line > 0 && static_cast<size_t>(line) <= lines.size() ?
               std::make_pair(lines[static_cast<size_t>(line) - 1].line, lines[static_cast<size_t>(line) - 1].second) :
               std::make_pair(0, false);
  };
  try
  {
    Map m = loadMapFromString(merged, map_path);
    m.relocateLines(where, obs_path);
    return m;
  }
  catch (const MapError& e)
  {
    if (e.line() <= 0)
      throw;
    const std::pair<int, bool> o = where(e.line());
    throw MapError(e.message(), o.second ? obs_path : map_path, o.first, e.element());
  }
}

}  // namespace osmag
