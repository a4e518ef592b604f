// Numeric flags of the command-line tools (osmag_render, osmag_plan, osmag_dump): a decimal number, finite, and
// its range, each tool wording its own one-line error around these.
#ifndef OSMAG_LLM_TOOLS_TOOL_FLAGS_H
#define OSMAG_LLM_TOOLS_TOOL_FLAGS_H

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace osmag
{
namespace tools
{

/// `v` is a decimal number strtod reads to the end (what Python's float() reads, without '_'; no hexadecimal,
/// which strtod also takes; inf and nan are numbers here): *out, true.
inline bool decimalNumber(const std::string& v, double* out)
{
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end == v.c_str() || *end != '\0' || v.find_first_of("xX") != std::string::npos)
    return false;
  *out = d;
  return true;
}

/// decimalNumber, and finite.
inline bool finiteNumber(const std::string& v, double* out)
{
  double d = 0.0;
  if (!decimalNumber(v, &d) || !std::isfinite(d))
    return false;
  *out = d;
  return true;
}

/// "" when lo < v (lo <= v when lo_inclusive) and v <= hi, else "FLAG must be in [lo, hi], not v".
inline std::string rangeProblem(const std::string& flag, double v, double lo, double hi, bool lo_inclusive)
{
  if (!(lo_inclusive ? v < lo : v <= lo) && !(v > hi))
    return "";
  char buf[200];
  std::snprintf(buf, sizeof(buf), "%s must be in %s%g, %g], not %g", flag.c_str(), lo_inclusive ? "[" : "(", lo, hi,
                v);
  return buf;
}

}  // namespace tools
}  // namespace osmag

#endif  // OSMAG_LLM_TOOLS_TOOL_FLAGS_H
