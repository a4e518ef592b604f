// A minimal JSON reader for the gtests of the map model (the test vectors' *.expected.json and errors.json).
// Test-only; no dependency beyond the standard library.  Throws std::runtime_error on malformed input.
#ifndef OSMAG_LLM_TEST_MAP_JSON_H
#define OSMAG_LLM_TEST_MAP_JSON_H

#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace testjson
{

struct Value
{
  enum Type
  {
    Null,
    Bool,
    Number,
    String,
    Array,
    Object
  } type = Null;
  bool b = false;
  double num = 0.0;
  std::string str;
  std::vector<Value> arr;
  std::vector<std::pair<std::string, Value>> obj;  // file order

  bool isNull() const { return type == Null; }
  bool has(const std::string& key) const
  {
    for (const auto& kv : obj)
      if (kv.first == key)
        return true;
    return false;
  }
  const Value& operator[](const std::string& key) const
  {
    for (const auto& kv : obj)
      if (kv.first == key)
        return kv.second;
    throw std::runtime_error("json: no key '" + key + "'");
  }
  const Value& operator[](size_t i) const { return arr.at(i); }
  size_t size() const { return type == Array ? arr.size() : obj.size(); }
  std::vector<std::string> strings() const
  {
    std::vector<std::string> out;
    for (const Value& v : arr)
      out.push_back(v.str);
    return out;
  }
};

class Parser
{
public:
  explicit Parser(const std::string& s) : s_(s) {}

  Value parse()
  {
    Value v = value();
    ws();
    if (i_ != s_.size())
      fail("trailing characters");
    return v;
  }

private:
  [[noreturn]] void fail(const std::string& what) const
  {
    throw std::runtime_error("json: " + what + " at offset " + std::to_string(i_));
  }
  void ws()
  {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r'))
      ++i_;
  }
  bool lit(const char* w)
  {
    const std::string t(w);
    if (s_.compare(i_, t.size(), t) == 0)
    {
      i_ += t.size();
      return true;
    }
    return false;
  }
  static void utf8(std::string* out, unsigned cp)
  {
    if (cp < 0x80)
      out->push_back(static_cast<char>(cp));
    else if (cp < 0x800)
    {
      out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
    else if (cp < 0x10000)
    {
      out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
    else
    {
      out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
  }
  unsigned hex4()
  {
    if (i_ + 4 > s_.size())
      fail("short \\u escape");
    const unsigned v = static_cast<unsigned>(std::strtoul(s_.substr(i_, 4).c_str(), nullptr, 16));
    i_ += 4;
    return v;
  }
  std::string string()
  {
    if (s_[i_] != '"')
      fail("string expected");
    ++i_;
    std::string out;
    while (true)
    {
      if (i_ >= s_.size())
        fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"')
        break;
      if (c != '\\')
      {
        out.push_back(c);
        continue;
      }
      const char e = s_[i_++];
      switch (e)
      {
        case 'n':
          out.push_back('\n');
          break;
        case 't':
          out.push_back('\t');
          break;
        case 'r':
          out.push_back('\r');
          break;
        case 'b':
          out.push_back('\b');
          break;
        case 'f':
          out.push_back('\f');
          break;
        case 'u':
        {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00 && s_.compare(i_, 2, "\\u") == 0)
          {
            i_ += 2;
            const unsigned lo = hex4();
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          }
          utf8(&out, cp);
          break;
        }
        default:
          out.push_back(e);
      }
    }
    return out;
  }
  Value value()
  {
    ws();
    if (i_ >= s_.size())
      fail("value expected");
    Value v;
    const char c = s_[i_];
    if (c == '{')
    {
      v.type = Value::Object;
      ++i_;
      ws();
      if (s_[i_] == '}')
      {
        ++i_;
        return v;
      }
      while (true)
      {
        ws();
        std::string k = string();
        ws();
        if (s_[i_++] != ':')
          fail("':' expected");
        v.obj.emplace_back(k, value());
        ws();
        if (s_[i_] == ',')
        {
          ++i_;
          continue;
        }
        if (s_[i_++] != '}')
          fail("'}' expected");
        return v;
      }
    }
    if (c == '[')
    {
      v.type = Value::Array;
      ++i_;
      ws();
      if (s_[i_] == ']')
      {
        ++i_;
        return v;
      }
      while (true)
      {
        v.arr.push_back(value());
        ws();
        if (s_[i_] == ',')
        {
          ++i_;
          continue;
        }
        if (s_[i_++] != ']')
          fail("']' expected");
        return v;
      }
    }
    if (c == '"')
    {
      v.type = Value::String;
      v.str = string();
      return v;
    }
    if (lit("null"))
      return v;
    if (lit("true"))
    {
      v.type = Value::Bool;
      v.b = true;
      return v;
    }
    if (lit("false"))
    {
      v.type = Value::Bool;
      return v;
    }
    char* end = nullptr;
    v.num = std::strtod(s_.c_str() + i_, &end);
    if (end == s_.c_str() + i_)
      fail("number expected");
    i_ = static_cast<size_t>(end - s_.c_str());
    v.type = Value::Number;
    return v;
  }

  const std::string& s_;
  size_t i_ = 0;
};

inline Value parseFile(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  return Parser(text).parse();
}

}  // namespace testjson

#endif  // OSMAG_LLM_TEST_MAP_JSON_H
