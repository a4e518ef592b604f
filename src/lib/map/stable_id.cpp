#include "osmag_llm/map/stable_id.h"

#include <algorithm>
#include <cstdio>
#include <cstddef>
#include <utility>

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
  // the requests in (prefix, key) order, stable: each run of equal pairs is one unique key, its requests in
  // request order (sorts of indices and flat vectors instead of maps of vectors: a 50,000-room map has 50,000 keys)
  const size_t m = req.size();
  std::vector<size_t> by_key(m);
  for (size_t e = 0; e < m; ++e)
    by_key[e] = e;
  auto pairLess = [&](size_t a, size_t b) {
    const int c = req[a].prefix.compare(req[b].prefix);
    return c != 0 ? c < 0 : req[a].key < req[b].key;
  };
  std::stable_sort(by_key.begin(), by_key.end(), pairLess);
  std::vector<size_t> run_start;  // per unique key: its first position in by_key
  for (size_t k = 0; k < m; ++k)
    if (k == 0 || pairLess(by_key[k - 1], by_key[k]))
      run_start.push_back(k);
  const size_t n = run_start.size();
  run_start.push_back(m);
  std::vector<std::string> full(n);
  std::vector<size_t> digits(n, 6);
  char buf[32];
  for (size_t i = 0; i < n; ++i)
  {
    std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(hash(req[by_key[run_start[i]]].key)));
    full[i] = buf;
  }
  auto prefixOf = [&](size_t i) -> const std::string& { return req[by_key[run_start[i]]].prefix; };
  // Distinct keys whose displayed ids clash get one more digit, until no clash is left.  Two distinct keys with
  // the same 64-bit hash would never stop growing in Python (a hang): here they stop at 16 digits and are told
  // apart by "~2", "~3", ... in key order.
  std::vector<std::string> base(n);
  std::vector<std::pair<std::string, size_t>> shown(n);  // (displayed id, unique key), sorted: clashes are runs
  while (true)
  {
    for (size_t i = 0; i < n; ++i)
      shown[i] = std::make_pair(prefixOf(i) + full[i].substr(0, digits[i]), i);
    std::sort(shown.begin(), shown.end());
    bool grew = false;
    for (size_t a = 0, b; a < n; a = b)
    {
      for (b = a + 1; b < n && shown[b].first == shown[a].first; ++b)
      {
      }
      if (b - a > 1)
        for (size_t k = a; k < b; ++k)
          if (digits[shown[k].second] < 16)
          {
            ++digits[shown[k].second];
            grew = true;
          }
    }
    if (!grew)
    {
      for (size_t a = 0, b; a < n; a = b)
      {
        for (b = a + 1; b < n && shown[b].first == shown[a].first; ++b)
        {
        }
        for (size_t k = a; k < b; ++k)  // within a clash, in key order (the sort's second member)
          base[shown[k].second] = k == a ? shown[a].first : shown[a].first + "~" + std::to_string(k - a + 1);
      }
      break;
    }
  }
  // elements with the same (prefix, key): the base id, then "-2", "-3", ... in element id order
  std::vector<std::string> out(m);
  std::vector<size_t> order;
  for (size_t u = 0; u < n; ++u)
  {
    order.assign(by_key.begin() + static_cast<std::ptrdiff_t>(run_start[u]),
                 by_key.begin() + static_cast<std::ptrdiff_t>(run_start[u + 1]));
    if (order.size() > 1)
      std::stable_sort(order.begin(), order.end(),
                       [&](size_t a, size_t b) { return elementIdLess(req[a].element_id, req[b].element_id); });
    for (size_t k = 0; k < order.size(); ++k)
      out[order[k]] = k == 0 ? base[u] : base[u] + "-" + std::to_string(k + 1);
  }
  return out;
}

}  // namespace osmag
