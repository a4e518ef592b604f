// A minimal JSON reader for `osmag plan --batch` requests (one object per line): objects, arrays, strings (with
// the common escapes), numbers, true / false / null. Enough for {"level": "1", "from": [x, y], "to": [[x, y], ...],
// "path": true}; errors are one message naming the byte offset. Header-only, used by src/tools/osmag_plan.cpp.
#pragma once

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace plan_batch
{
struct Json
{
  enum Type
  {
    kNull,
    kBool,
    kNumber,
    kString,
    kArray,
    kObject
  };
  Type type = kNull;
  bool b = false;
  double num = 0.0;
  std::string str;
  std::vector<Json> items;
  std::map<std::string, Json> fields;

  const Json* get(const std::string& key) const
  {
    auto it = fields.find(key);
    return it == fields.end() ? nullptr : &it->second;
  }
};

class Parser
{
public:
  explicit Parser(const std::string& text) : s_(text) {}

  Json parseDocument()
  {
    Json v = value(0);
    skip();
    if (i_ != s_.size())
      fail("trailing characters");
    return v;
  }

private:
  const std::string& s_;
  size_t i_ = 0;

  [[noreturn]] void fail(const std::string& what) const
  {
    throw std::runtime_error("bad JSON at byte " + std::to_string(i_) + ": " + what);
  }

  void skip()
  {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_])))
      ++i_;
  }

  bool eat(char c)
  {
    skip();
    if (i_ < s_.size() && s_[i_] == c)
    {
      ++i_;
      return true;
    }
    return false;
  }

  Json value(int depth)
  {
    if (depth > 16)
      fail("nested too deeply");
    skip();
    if (i_ >= s_.size())
      fail("unexpected end");
    const char c = s_[i_];
    Json v;
    if (c == '{')
    {
      ++i_;
      v.type = Json::kObject;
      if (eat('}'))
        return v;
      do
      {
        skip();
        if (i_ >= s_.size() || s_[i_] != '"')
          fail("expected a key");
        const std::string key = string();
        if (!eat(':'))
          fail("expected ':'");
        v.fields[key] = value(depth + 1);
      } while (eat(','));
      if (!eat('}'))
        fail("expected ',' or '}'");
      return v;
    }
    if (c == '[')
    {
      ++i_;
      v.type = Json::kArray;
      if (eat(']'))
        return v;
      do
        v.items.push_back(value(depth + 1));
      while (eat(','));
      if (!eat(']'))
        fail("expected ',' or ']'");
      return v;
    }
    if (c == '"')
    {
      v.type = Json::kString;
      v.str = string();
      return v;
    }
    for (const char* word : {"true", "false", "null"})
    {
      const std::string w(word);
      if (s_.compare(i_, w.size(), w) == 0)
      {
        i_ += w.size();
        v.type = w == "null" ? Json::kNull : Json::kBool;
        v.b = w == "true";
        return v;
      }
    }
    const char* start = s_.c_str() + i_;
    char* end = nullptr;
    v.num = std::strtod(start, &end);
    if (end == start || !std::isfinite(v.num))
      fail("expected a value");
    i_ += static_cast<size_t>(end - start);
    v.type = Json::kNumber;
    return v;
  }

  std::string string()
  {
    std::string out;
    ++i_;  // opening quote
    while (i_ < s_.size() && s_[i_] != '"')
    {
      char c = s_[i_++];
      if (c == '\\')
      {
        if (i_ >= s_.size())
          fail("unterminated escape");
        const char e = s_[i_++];
        switch (e)
        {
          case 'n': c = '\n'; break;
          case 't': c = '\t'; break;
          case 'r': c = '\r'; break;
          case 'b': c = '\b'; break;
          case 'f': c = '\f'; break;
          case '"': case '\\': case '/': c = e; break;
          default: fail("unsupported escape");
        }
      }
      out += c;
    }
    if (i_ >= s_.size())
      fail("unterminated string");
    ++i_;
    return out;
  }
};

/// [x, y] with finite |x|, |y| <= 1e7 into *x, *y; false otherwise.
inline bool readPoint(const Json* j, double* x, double* y)
{
  if (!j || j->type != Json::kArray || j->items.size() != 2)
    return false;
  for (const auto& it : j->items)
    if (it.type != Json::kNumber || std::fabs(it.num) > 1e7)
      return false;
  *x = j->items[0].num;
  *y = j->items[1].num;
  return true;
}

/// A parsed request line: {"level": L, "from": [x, y], "to": [[x, y], ...], "path": bool}.
struct Request
{
  std::string level;
  double from_x = 0.0, from_y = 0.0;
  std::vector<std::pair<double, double>> goals;
  bool want_path = false;
};

/// Parses and checks one request line; throws std::runtime_error naming the field.
inline Request parseRequest(const std::string& line)
{
  const Json req = Parser(line).parseDocument();
  if (req.type != Json::kObject)
    throw std::runtime_error("a request is a JSON object {\"level\", \"from\", \"to\"}");
  for (const auto& kv : req.fields)
    if (kv.first != "level" && kv.first != "from" && kv.first != "to" && kv.first != "path")
      throw std::runtime_error("unknown field '" + kv.first + "' (allowed: level, from, to, path)");
  Request r;
  const Json* lv = req.get("level");
  if (!lv || lv->type != Json::kString)
    throw std::runtime_error("field 'level': a string such as \"1\" is required");
  r.level = lv->str;
  if (!readPoint(req.get("from"), &r.from_x, &r.from_y))
    throw std::runtime_error("field 'from': [x, y] in metres is required");
  const Json* to = req.get("to");
  if (!to || to->type != Json::kArray || to->items.empty() || to->items.size() > 10000)
    throw std::runtime_error("field 'to': a list of 1 to 10000 points [x, y] is required");
  r.goals.resize(to->items.size());
  for (size_t i = 0; i < r.goals.size(); ++i)
    if (!readPoint(&to->items[i], &r.goals[i].first, &r.goals[i].second))
      throw std::runtime_error("field 'to': item " + std::to_string(i) + " is not [x, y]");
  const Json* want = req.get("path");
  r.want_path = want && want->type == Json::kBool && want->b;
  return r;
}

inline std::string quote(const std::string& s)
{
  std::string out = "\"";
  for (char c : s)
  {
    if (c == '"' || c == '\\')
      out += '\\';
    if (c == '\n')
    {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}
}  // namespace plan_batch
