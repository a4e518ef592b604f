// Observations overlay merged into a map (include/osmag_llm/map/observations.h; the Python model does the same in
// src/osmag_llm/map/observations.py, merge_tree).
#include "osmag_llm/map/observations.h"

#include <sys/stat.h>

#include <map>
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

/// Element names of the parsed tree are lxml's ("{uri}name" for namespaced ones); OSM files have none, and a
/// namespaced element cannot be written back faithfully, so it is refused.
void writeElement(std::ostringstream& os, const detail::XmlElement& e, const std::string& path)
{
  if (!e.name.empty() && e.name[0] == '{')
    throw MapError("namespaced element " + e.name + " cannot be merged", path, e.line);
  os << '<' << e.name;
  for (const auto& kv : e.attrs)
  {
    if (!kv.first.empty() && kv.first[0] == '{')
      throw MapError("namespaced attribute " + kv.first + " cannot be merged", path, e.line, "<" + e.name + ">");
    os << ' ' << kv.first << "=\"" << escapeAttr(kv.second) << '"';
  }
  if (e.children.empty())
  {
    os << "/>\n";
    return;
  }
  os << ">\n";
  for (const detail::XmlElement& c : e.children)
    writeElement(os, c, path);
  os << "</" << e.name << ">\n";
}

}  // namespace

std::string mergeObservationsXml(const std::string& map_xml, const std::string& obs_xml, const std::string& map_path,
                                 const std::string& obs_path)
{
  detail::XmlElement root = detail::parseXml(map_xml, map_path);
  const detail::XmlElement obs = detail::parseXml(obs_xml, obs_path);
  if (obs.name != "osm")
    throw MapError("not an observations file (root <" + obs.name + ">, expected <osm>)", obs_path, obs.line);
  std::map<std::string, size_t> by_id;
  int last_node = -1;
  for (size_t i = 0; i < root.children.size(); ++i)
  {
    const detail::XmlElement& c = root.children[i];
    if (c.name != "node")
      continue;
    last_node = static_cast<int>(i);
    const std::string* id = c.get("id");
    if (id != nullptr)
      by_id.emplace(*id, i);
  }
  for (const detail::XmlElement& n : obs.children)
  {
    const std::string* id = n.get("id");
    if (n.name != "node" || id == nullptr || id->empty())
      throw MapError("an observations file holds only <node id=...> elements", obs_path, n.line, "<" + n.name + ">");
    auto it = by_id.find(*id);
    if (it != by_id.end())
    {
      root.children[it->second] = n;
      continue;
    }
    const size_t at = static_cast<size_t>(last_node + 1);
    root.children.insert(root.children.begin() + static_cast<std::ptrdiff_t>(at), n);
    for (auto& kv : by_id)
      if (kv.second >= at)
        ++kv.second;
    by_id.emplace(*id, at);
    last_node = static_cast<int>(at);
  }
  std::ostringstream os;
  os << "<?xml version='1.0' encoding='UTF-8'?>\n";
  writeElement(os, root, map_path);
  return os.str();
}

Map loadMapWithObservations(const std::string& map_path, const std::string& obs_path, const LoadOptions& options)
{
  struct stat st;
  if (obs_path.empty() || ::stat(obs_path.c_str(), &st) != 0)
    return loadMap(map_path, options);
  const std::string map_xml = detail::readFileLimited(map_path, options.max_bytes);
  const std::string obs_xml = detail::readFileLimited(obs_path, options.max_bytes);
  return loadMapFromString(mergeObservationsXml(map_xml, obs_xml, map_path, obs_path), map_path);
}

}  // namespace osmag
