// Internal: the few Python built-ins whose exact behaviour the map model depends on (str.strip(), float(),
// round(x, 4), repr(float), json.dumps string escaping, slicing by code points).  Not part of the public API.
#ifndef OSMAG_LLM_MAP_PYCOMPAT_H
#define OSMAG_LLM_MAP_PYCOMPAT_H

#include <cstddef>
#include <string>

namespace osmag
{
namespace py
{

/// str.strip() with no argument: removes Unicode white space (str.isspace()) from both ends of UTF-8 text.
std::string strip(const std::string& s);
/// str.strip(chars) for ASCII `chars`.
std::string stripChars(const std::string& s, const std::string& chars);
/// float(s): Python's float syntax (white space around, '_' between digits, inf/infinity/nan any case).
/// Returns false where Python raises ValueError.  Non-ASCII decimal digits are not accepted (Python accepts them).
bool parseFloat(const std::string& s, double* out);
/// parseFloat of the n characters at text (the common plain decimal form without a copy).
bool parseFloat(const char* text, size_t n, double* out);
/// float() of the n characters at text when they are [+-]digits[.digits] (at most 63 of them), else false.
bool parsePlainDecimal(const char* text, size_t n, double* out);
/// int(s) for the decimal form (white space around, sign, '_' between digits): on success the digits without sign,
/// '_' and leading zeros ("0" for zero) in *digits, so that |value| compares as (length, text).
bool parseIntDigits(const std::string& s, std::string* digits);
/// round(v, 4)
double round4(double v);
/// repr(float) / json.dumps(float): shortest round-trip text, "1.0", "-0.0", "1e-05", "1e+16", "inf", "nan".
std::string floatRepr(double v);
/// "%g" of printf (Python's "%g" % v gives the same text).
std::string formatG(double v);
/// "%.7f"
std::string format7f(double v);
/// json.dumps(s) with ensure_ascii=True: quoted, non-ASCII as \uXXXX (surrogate pairs above the BMP).
std::string jsonString(const std::string& utf8);
/// s[:n] by code points (UTF-8).
std::string prefixCodepoints(const std::string& utf8, size_t n);
/// True when s is valid UTF-8 (no overlong forms, no surrogates, <= U+10FFFF).
bool validUtf8(const std::string& s, size_t* bad_offset = nullptr);

}  // namespace py
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_PYCOMPAT_H
