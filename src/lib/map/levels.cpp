#include "osmag_llm/map/levels.h"

#include <algorithm>
#include <cmath>

#include "pycompat.h"

namespace osmag
{

std::vector<std::string> splitLevels(const std::string& raw)
{
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= raw.size())
  {
    size_t end = raw.find(';', start);
    if (end == std::string::npos)
      end = raw.size();
    const std::string tok = py::strip(raw.substr(start, end - start));
    if (!tok.empty() && std::find(out.begin(), out.end(), tok) == out.end())
      out.push_back(tok);
    start = end + 1;
  }
  return out;
}

std::string joinLevels(const std::vector<std::string>& levels)
{
  std::string out;
  for (size_t i = 0; i < levels.size(); ++i)
  {
    if (i)
      out += ";";
    out += levels[i];
  }
  return out;
}

namespace
{
struct LevelKey
{
  int cls;  // 0 numeric, 1 text
  double value;
};

LevelKey keyOf(const std::string& level)
{
  double v;
  if (py::parseFloat(level, &v))
    return LevelKey{0, v};
  return LevelKey{1, 0.0};
}
}  // namespace

bool levelLess(const std::string& a, const std::string& b)
{
  const LevelKey ka = keyOf(a), kb = keyOf(b);
  if (ka.cls != kb.cls)
    return ka.cls < kb.cls;
  if (ka.cls == 0 && ka.value != kb.value)
  {
    // NaN levels ("nan") have no order in Python either; here they sort after every number.
    if (std::isnan(ka.value) || std::isnan(kb.value))
    {
      if (std::isnan(ka.value) != std::isnan(kb.value))
        return std::isnan(kb.value);
    }
    else
    {
      return ka.value < kb.value;
    }
  }
  return a < b;
}

std::vector<std::string> sortedLevels(const std::vector<std::string>& levels)
{
  std::vector<std::string> out(levels);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  std::sort(out.begin(), out.end(), levelLess);
  return out;
}

bool levelsOverlap(const std::vector<std::string>& a, const std::vector<std::string>& b)
{
  for (const std::string& x : b)
    if (std::find(a.begin(), a.end(), x) != a.end())
      return true;
  return false;
}

bool hasLevel(const std::vector<std::string>& levels, const std::string& level)
{
  return std::find(levels.begin(), levels.end(), level) != levels.end();
}

bool sameLevel(const std::string& a, const std::string& b)
{
  if (a == b)
    return true;
  const LevelKey ka = keyOf(a), kb = keyOf(b);
  return ka.cls == 0 && kb.cls == 0 && ka.value == kb.value;
}

}  // namespace osmag
