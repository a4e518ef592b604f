#include "osmag_llm/map/stable_id.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "pycompat.h"

namespace osmag
{

uint64_t fnv1a64(const std::string& text)
{
  uint64_t h = 0xCBF29CE484222325ULL;
  for (unsigned char c : text)
  {
    h ^= c;
    h *= 0x100000001B3ULL;  // mod 2^64
  }
  return h;
}

std::string nodeKey(const std::string& kind, const std::string& label, const std::string& level_raw, double lat,
                    double lon)
{
  return kind + "|" + label + "|" + level_raw + "|" + py::format7f(lat) + "," + py::format7f(lon);
}

std::string areaKey(const std::string& name, const std::string& level_raw, double mean_lat, double mean_lon)
{
  return "area|" + name + "|" + level_raw + "|" + py::format7f(mean_lat) + "," + py::format7f(mean_lon);
}

namespace
{
struct IdOrder
{
  int cls;
  std::string digits;  // |value| without leading zeros
  std::string text;
};

IdOrder idOrder(const std::string& eid)
{
  IdOrder o;
  o.text = eid;
  if (py::parseIntDigits(eid, &o.digits))
    o.cls = 0;
  else
    o.cls = 1;
  return o;
}
}  // namespace

bool elementIdLess(const std::string& a, const std::string& b)
{
  const IdOrder x = idOrder(a), y = idOrder(b);
  if (x.cls != y.cls)
    return x.cls < y.cls;
  if (x.cls == 0 && x.digits != y.digits)
  {
    if (x.digits.size() != y.digits.size())
      return x.digits.size() < y.digits.size();
    return x.digits < y.digits;
  }
  return x.text < y.text;
}

std::vector<std::string> assignStableIds(const std::vector<StableIdRequest>& req)
{
  return assignStableIds(req, &fnv1a64);
}

std::vector<std::string> assignStableIds(const std::vector<StableIdRequest>& req, uint64_t (*hash)(const std::string&))
{
  // unique (prefix, key) pairs, sorted
  std::vector<std::pair<std::string, std::string>> unique;
  unique.reserve(req.size());
  for (const StableIdRequest& r : req)
    unique.emplace_back(r.prefix, r.key);
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  const size_t n = unique.size();
  std::vector<std::string> full(n);
  std::vector<size_t> digits(n, 6);
  char buf[32];
  for (size_t i = 0; i < n; ++i)
  {
    std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(hash(unique[i].second)));
    full[i] = buf;
  }
  auto idOf = [&](size_t i) { return unique[i].first + full[i].substr(0, digits[i]); };
  // Distinct keys whose displayed ids clash get one more digit, until no clash is left.  Two distinct keys with
  // the same 64-bit hash would never stop growing in Python (a hang): here they stop at 16 digits and are told
  // apart by "-2", "-3", ... in key order.
  std::vector<std::string> base(n);
  while (true)
  {
    std::map<std::string, std::vector<size_t>> groups;
    for (size_t i = 0; i < n; ++i)
      groups[idOf(i)].push_back(i);
    bool grew = false;
    for (auto& g : groups)
      if (g.second.size() > 1)
        for (size_t i : g.second)
          if (digits[i] < 16)
          {
            ++digits[i];
            grew = true;
          }
    if (!grew)
    {
      for (auto& g : groups)
        for (size_t k = 0; k < g.second.size(); ++k)
          base[g.second[k]] = k == 0 ? g.first : g.first + "~" + std::to_string(k + 1);
      break;
    }
  }
  // elements with the same (prefix, key): the base id, then "-2", "-3", ... in element id order
  std::vector<std::string> out(req.size());
  std::map<size_t, std::vector<size_t>> members;
  for (size_t e = 0; e < req.size(); ++e)
  {
    const size_t u = static_cast<size_t>(
        std::lower_bound(unique.begin(), unique.end(), std::make_pair(req[e].prefix, req[e].key)) - unique.begin());
    members[u].push_back(e);
  }
  for (auto& g : members)
  {
    std::vector<size_t> order(g.second);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return elementIdLess(req[a].element_id, req[b].element_id); });
    for (size_t k = 0; k < order.size(); ++k)
      out[order[k]] = k == 0 ? base[g.first] : base[g.first] + "-" + std::to_string(k + 1);
  }
  return out;
}

}  // namespace osmag
