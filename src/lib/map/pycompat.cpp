#include "pycompat.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace osmag
{
namespace py
{

namespace
{

// Decode one code point at s[i]; returns its length (1 for a byte that does not start valid UTF-8).
size_t decode(const std::string& s, size_t i, unsigned* cp)
{
  const unsigned char c = static_cast<unsigned char>(s[i]);
  if (c < 0x80)
  {
    *cp = c;
    return 1;
  }
  size_t len = 0;
  unsigned v = 0;
  if ((c & 0xE0) == 0xC0)
  {
    len = 2;
    v = c & 0x1F;
  }
  else if ((c & 0xF0) == 0xE0)
  {
    len = 3;
    v = c & 0x0F;
  }
  else if ((c & 0xF8) == 0xF0)
  {
    len = 4;
    v = c & 0x07;
  }
  else
  {
    *cp = 0xFFFD;
    return 1;
  }
  if (i + len > s.size())
  {
    *cp = 0xFFFD;
    return 1;
  }
  for (size_t k = 1; k < len; ++k)
  {
    const unsigned char cc = static_cast<unsigned char>(s[i + k]);
    if ((cc & 0xC0) != 0x80)
    {
      *cp = 0xFFFD;
      return 1;
    }
    v = (v << 6) | (cc & 0x3F);
  }
  *cp = v;
  return len;
}

bool isPySpace(unsigned cp)
{
  // str.isspace(): bidirectional class WS, B or S, or category Zs.
  if ((cp >= 0x09 && cp <= 0x0D) || (cp >= 0x1C && cp <= 0x20))
    return true;
  switch (cp)
  {
    case 0x85:
    case 0xA0:
    case 0x1680:
    case 0x2028:
    case 0x2029:
    case 0x202F:
    case 0x205F:
    case 0x3000:
      return true;
    default:
      return cp >= 0x2000 && cp <= 0x200A;
  }
}

// Python digitpart: digit (["_"] digit)*.  Appends the digits to *out; returns the position after it or `i` when
// there is no digit at i.
size_t digitPart(const std::string& s, size_t i, std::string* out)
{
  if (i >= s.size() || s[i] < '0' || s[i] > '9')
    return i;
  while (i < s.size())
  {
    if (s[i] >= '0' && s[i] <= '9')
    {
      out->push_back(s[i]);
      ++i;
    }
    else if (s[i] == '_' && i + 1 < s.size() && s[i + 1] >= '0' && s[i + 1] <= '9' && !out->empty())
    {
      ++i;
    }
    else
    {
      break;
    }
  }
  return i;
}

bool iequals(const std::string& a, const char* b)
{
  const size_t n = std::strlen(b);
  if (a.size() != n)
    return false;
  for (size_t i = 0; i < n; ++i)
  {
    char c = a[i];
    if (c >= 'A' && c <= 'Z')
      c = static_cast<char>(c - 'A' + 'a');
    if (c != b[i])
      return false;
  }
  return true;
}

}  // namespace

std::string strip(const std::string& s)
{
  size_t i = 0, b = std::string::npos, e = 0;
  while (i < s.size())
  {
    unsigned cp;
    const size_t len = decode(s, i, &cp);
    if (!isPySpace(cp))
    {
      if (b == std::string::npos)
        b = i;
      e = i + len;
    }
    i += len;
  }
  return b == std::string::npos ? std::string() : s.substr(b, e - b);
}

std::string stripChars(const std::string& s, const std::string& chars)
{
  size_t b = 0, e = s.size();
  while (b < e && chars.find(s[b]) != std::string::npos)
    ++b;
  while (e > b && chars.find(s[e - 1]) != std::string::npos)
    --e;
  return s.substr(b, e - b);
}

bool parseFloat(const std::string& text, double* out)
{
  const std::string s = strip(text);
  if (s.empty())
    return false;
  size_t i = 0;
  std::string clean;
  if (s[i] == '+' || s[i] == '-')
    clean.push_back(s[i++]);
  const std::string rest = s.substr(i);
  if (iequals(rest, "inf") || iequals(rest, "infinity"))
  {
    *out = clean == "-" ? -HUGE_VAL : HUGE_VAL;
    return true;
  }
  if (iequals(rest, "nan"))
  {
    *out = std::nan("");
    return true;
  }
  std::string intd, fracd, expd;
  size_t j = digitPart(s, i, &intd);
  bool have_digits = !intd.empty();
  if (j < s.size() && s[j] == '.')
  {
    ++j;
    const size_t k = digitPart(s, j, &fracd);
    if (k == j && !have_digits)
      return false;  // "." alone
    j = k;
    have_digits = true;
  }
  if (!have_digits)
    return false;
  if (j < s.size() && (s[j] == 'e' || s[j] == 'E'))
  {
    ++j;
    std::string sign;
    if (j < s.size() && (s[j] == '+' || s[j] == '-'))
      sign.push_back(s[j++]);
    const size_t k = digitPart(s, j, &expd);
    if (k == j)
      return false;
    j = k;
    expd = sign + expd;
  }
  if (j != s.size())
    return false;
  clean += intd.empty() ? "0" : intd;
  if (!fracd.empty())
    clean += "." + fracd;
  if (!expd.empty())
    clean += "e" + expd;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(clean.c_str(), &end);  // ERANGE: +-inf or a denormal/0, as Python
  *out = v;
  return end && *end == '\0';
}

namespace
{

const double kPow10[] = { 1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                          1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };

// [+-]digits.digits (checked by the caller) with at most 2^53 as its digits and at most 22 of them after the point:
// the value is digits / 10^k, both exact doubles, so the one IEEE division is the correctly rounded value -- what
// strtod gives (Clinger's fast path).  Anything else returns false.
bool exactDecimal(const char* text, size_t n, double* out)
{
  size_t i = text[0] == '+' || text[0] == '-' ? 1 : 0;
  uint64_t m = 0;
  int frac = -1;  // digits after the point, -1 before it
  for (; i < n; ++i)
  {
    if (text[i] == '.')
    {
      frac = 0;
      continue;
    }
    if (m > (uint64_t(1) << 53) / 10)
      return false;
    m = m * 10 + static_cast<uint64_t>(text[i] - '0');
    if (frac >= 0)
      ++frac;
  }
  if (m > (uint64_t(1) << 53) || frac > 22)
    return false;
  const double v = static_cast<double>(m) / kPow10[frac < 0 ? 0 : frac];
  *out = text[0] == '-' ? -v : v;
  return true;
}

}  // namespace

bool parsePlainDecimal(const char* text, size_t n, double* out)
{
  // [+-]digits[.digits] (every coordinate of an OSM file): Python's float() of it is the correctly rounded value,
  // which exactDecimal or else strtod gives.
  char buf[64];
  if (n == 0 || n >= sizeof(buf))
    return false;
  size_t i = text[0] == '+' || text[0] == '-' ? 1 : 0;
  const size_t d0 = i;
  while (i < n && text[i] >= '0' && text[i] <= '9')
    ++i;
  bool plain = i > d0;
  if (plain && i < n)
  {
    plain = text[i] == '.';
    const size_t f0 = ++i;
    while (i < n && text[i] >= '0' && text[i] <= '9')
      ++i;
    plain = plain && i > f0 && i == n;
  }
  if (!plain)
    return false;
  if (exactDecimal(text, n, out))
    return true;
  std::memcpy(buf, text, n);
  buf[n] = '\0';
  *out = std::strtod(buf, nullptr);
  return true;
}

bool parseFloat(const char* text, size_t n, double* out)
{
  return parsePlainDecimal(text, n, out) || parseFloat(std::string(text, n), out);
}

bool parseIntDigits(const std::string& text, std::string* digits)
{
  const std::string s = strip(text);
  size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-'))
    ++i;
  std::string d;
  const size_t j = digitPart(s, i, &d);
  if (d.empty() || j != s.size())
    return false;
  size_t nz = d.find_first_not_of('0');
  *digits = nz == std::string::npos ? std::string("0") : d.substr(nz);
  return true;
}

double round4(double v)
{
  if (!std::isfinite(v))
    return v;
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%.4f", v);  // correctly rounded from the exact binary value, as CPython's round
  return std::strtod(buf, nullptr);
}

std::string floatRepr(double v)
{
  if (std::isnan(v))
    return "NaN";  // json.dumps spelling
  if (std::isinf(v))
    return v > 0 ? "Infinity" : "-Infinity";
  char buf[64];
  int prec = 1;
  for (; prec <= 17; ++prec)
  {
    std::snprintf(buf, sizeof(buf), "%.*e", prec - 1, v);
    if (std::strtod(buf, nullptr) == v)
      break;
  }
  // buf = [-]d.ddde[+-]XX ; split into digits and decimal exponent
  std::string t(buf);
  bool neg = false;
  if (!t.empty() && t[0] == '-')
  {
    neg = true;
    t = t.substr(1);
  }
  const size_t epos = t.find('e');
  std::string mant = t.substr(0, epos);
  const int exp10 = std::atoi(t.c_str() + epos + 1);
  std::string digits;
  for (char c : mant)
    if (c != '.')
      digits.push_back(c);
  while (digits.size() > 1 && digits.back() == '0')
    digits.pop_back();
  std::string out = neg ? "-" : "";
  // Python repr: fixed notation when -4 <= exp10 < 16, else scientific
  if (exp10 >= -4 && exp10 < 16)
  {
    if (exp10 < 0)
    {
      out += "0.";
      out += std::string(static_cast<size_t>(-exp10 - 1), '0');
      out += digits;
    }
    else
    {
      const size_t point = static_cast<size_t>(exp10) + 1;
      if (digits.size() <= point)
      {
        out += digits + std::string(point - digits.size(), '0') + ".0";
      }
      else
      {
        out += digits.substr(0, point) + "." + digits.substr(point);
      }
    }
  }
  else
  {
    out += digits.substr(0, 1);
    if (digits.size() > 1)
      out += "." + digits.substr(1);
    char e[16];
    std::snprintf(e, sizeof(e), "e%c%02d", exp10 < 0 ? '-' : '+', exp10 < 0 ? -exp10 : exp10);
    out += e;
  }
  return out;
}

std::string formatG(double v)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

std::string format7f(double v)
{
  // |v| < 2^40 / 10^7: r = v * 10^7 is within 2^-13 of the exact product, so unless its fraction is near .5 it
  // rounds to the digits printf("%.7f") gives (from the exact binary value, ties to even); else printf itself.
  const double a = std::fabs(v);
  if (a < 109951.0)
  {
    const double r = a * 1e7;
    const double ip = std::floor(r);
    const double f = r - ip;  // exact
    if (std::fabs(f - 0.5) > 1e-3)
    {
      uint64_t d = static_cast<uint64_t>(ip) + (f > 0.5 ? 1 : 0);
      char out[32];
      char* e = out + sizeof(out);
      char* b = e;
      for (int k = 0; k < 7; ++k, d /= 10)
        *--b = static_cast<char>('0' + d % 10);
      *--b = '.';
      do
        *--b = static_cast<char>('0' + d % 10);
      while (d /= 10);
      if (std::signbit(v))
        *--b = '-';
      return std::string(b, static_cast<size_t>(e - b));
    }
  }
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%.7f", v);
  return buf;
}

std::string jsonString(const std::string& s)
{
  std::string out = "\"";
  size_t i = 0;
  char buf[16];
  while (i < s.size())
  {
    unsigned cp;
    const size_t len = decode(s, i, &cp);
    i += len;
    switch (cp)
    {
      case '"':
        out += "\\\"";
        continue;
      case '\\':
        out += "\\\\";
        continue;
      case '\n':
        out += "\\n";
        continue;
      case '\r':
        out += "\\r";
        continue;
      case '\t':
        out += "\\t";
        continue;
      case '\b':
        out += "\\b";
        continue;
      case '\f':
        out += "\\f";
        continue;
      default:
        break;
    }
    if (cp >= 0x20 && cp < 0x7F)
    {
      out.push_back(static_cast<char>(cp));
    }
    else if (cp < 0x10000)
    {
      std::snprintf(buf, sizeof(buf), "\\u%04x", cp);
      out += buf;
    }
    else
    {
      const unsigned v = cp - 0x10000;
      std::snprintf(buf, sizeof(buf), "\\u%04x\\u%04x", 0xD800 + (v >> 10), 0xDC00 + (v & 0x3FF));
      out += buf;
    }
  }
  out += "\"";
  return out;
}

std::string prefixCodepoints(const std::string& s, size_t n)
{
  size_t i = 0, count = 0;
  while (i < s.size() && count < n)
  {
    unsigned cp;
    i += decode(s, i, &cp);
    ++count;
  }
  return s.substr(0, i);
}

bool validUtf8(const std::string& s, size_t* bad_offset)
{
  size_t i = 0;
  const size_t n = s.size();
  while (i < n)
  {
    if (i + 8 <= n)  // eight ASCII bytes at once (most of an OSM file)
    {
      uint64_t w;
      std::memcpy(&w, s.data() + i, 8);
      if ((w & 0x8080808080808080ULL) == 0)
      {
        i += 8;
        continue;
      }
    }
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t len;
    unsigned v, min;
    if (c < 0x80)
    {
      ++i;
      continue;
    }
    if ((c & 0xE0) == 0xC0)
    {
      len = 2;
      v = c & 0x1F;
      min = 0x80;
    }
    else if ((c & 0xF0) == 0xE0)
    {
      len = 3;
      v = c & 0x0F;
      min = 0x800;
    }
    else if ((c & 0xF8) == 0xF0)
    {
      len = 4;
      v = c & 0x07;
      min = 0x10000;
    }
    else
    {
      if (bad_offset)
        *bad_offset = i;
      return false;
    }
    bool ok = i + len <= n;
    for (size_t k = 1; ok && k < len; ++k)
    {
      const unsigned char cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80)
        ok = false;
      else
        v = (v << 6) | (cc & 0x3F);
    }
    if (!ok || v < min || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF))
    {
      if (bad_offset)
        *bad_offset = i;
      return false;
    }
    i += len;
  }
  return true;
}

}  // namespace py
}  // namespace osmag
