// canonical.py's dump_model + json.dumps(indent=1, sort_keys=True), byte for byte.
#include "osmag_llm/map/canonical.h"

#include <algorithm>
#include <map>

#include "pycompat.h"

namespace osmag
{

namespace
{

struct JVal
{
  enum Type
  {
    Null,
    Int,
    Float,
    Str,
    Arr,
    Obj
  } type = Null;
  long long i = 0;
  double f = 0.0;
  std::string s;
  std::vector<JVal> a;
  std::map<std::string, JVal> o;  // sort_keys=True

  static JVal null() { return JVal(); }
  static JVal integer(long long v)
  {
    JVal j;
    j.type = Int;
    j.i = v;
    return j;
  }
  static JVal number(double v)
  {
    JVal j;
    j.type = Float;
    j.f = v;
    return j;
  }
  static JVal str(const std::string& v)
  {
    JVal j;
    j.type = Str;
    j.s = v;
    return j;
  }
  static JVal strOrNull(const std::string& v) { return v.empty() ? null() : str(v); }
  static JVal arr()
  {
    JVal j;
    j.type = Arr;
    return j;
  }
  static JVal obj()
  {
    JVal j;
    j.type = Obj;
    return j;
  }
  static JVal strings(const std::vector<std::string>& v)
  {
    JVal j = arr();
    for (const std::string& x : v)
      j.a.push_back(str(x));
    return j;
  }
  static JVal point(const Point& p)
  {
    JVal j = arr();
    j.a.push_back(number(py::round4(p.x) + 0.0));  // + 0.0: -0.0 dumps as 0.0 (canonical.py's _r)
    j.a.push_back(number(py::round4(p.y) + 0.0));
    return j;
  }
  JVal& operator[](const std::string& key) { return o[key]; }
};

void dump(const JVal& v, int indent, std::string* out)
{
  switch (v.type)
  {
    case JVal::Null:
      *out += "null";
      return;
    case JVal::Int:
      *out += std::to_string(v.i);
      return;
    case JVal::Float:
      *out += py::floatRepr(v.f);
      return;
    case JVal::Str:
      *out += py::jsonString(v.s);
      return;
    case JVal::Arr:
    {
      if (v.a.empty())
      {
        *out += "[]";
        return;
      }
      *out += "[";
      for (size_t k = 0; k < v.a.size(); ++k)
      {
        *out += k ? ",\n" : "\n";
        out->append(static_cast<size_t>(indent + 1), ' ');
        dump(v.a[k], indent + 1, out);
      }
      *out += "\n";
      out->append(static_cast<size_t>(indent), ' ');
      *out += "]";
      return;
    }
    case JVal::Obj:
    {
      if (v.o.empty())
      {
        *out += "{}";
        return;
      }
      *out += "{";
      bool first = true;
      for (const auto& kv : v.o)
      {
        *out += first ? "\n" : ",\n";
        first = false;
        out->append(static_cast<size_t>(indent + 1), ' ');
        *out += py::jsonString(kv.first);
        *out += ": ";
        dump(kv.second, indent + 1, out);
      }
      *out += "\n";
      out->append(static_cast<size_t>(indent), ' ');
      *out += "}";
      return;
    }
  }
}

}  // namespace

std::string canonicalJson(const Map& m)
{
  JVal root = JVal::obj();
  JVal& origin = root["origin"] = JVal::obj();
  origin["lat"] = JVal::number(m.originLat());
  origin["lon"] = JVal::number(m.originLon());
  origin["source"] = JVal::str(toString(m.originSource()));
  root["levels"] = JVal::strings(m.levels());

  JVal& nodes = root["nodes"] = JVal::obj();
  for (const Node& n : m.nodes())
    nodes[n.id] = JVal::point(n.point());

  std::vector<const Area*> areas;
  for (const Area& a : m.areas())
    areas.push_back(&a);
  std::stable_sort(areas.begin(), areas.end(), [](const Area* x, const Area* y) { return x->id < y->id; });
  JVal& ja = root["areas"] = JVal::arr();
  for (const Area* a : areas)
  {
    JVal d = JVal::obj();
    d["id"] = JVal::str(a->id);
    d["sid"] = JVal::str(a->sid);
    d["name"] = JVal::str(a->name);
    d["levels"] = JVal::strings(a->levels);
    d["area_type"] = JVal::str(a->area_type);
    d["usage"] = JVal::str(a->usage);
    d["height"] = a->has_height ? JVal::number(a->height) : JVal::null();
    d["parent"] = JVal::strOrNull(a->parent_id);
    d["parent_how"] = JVal::str(toString(a->parent_how));
    JVal poly = JVal::arr();
    for (const Point& p : a->polygon)
      poly.a.push_back(JVal::point(p));
    d["polygon"] = poly;
    ja.a.push_back(d);
  }

  std::vector<const Passage*> passages;
  for (const Passage& p : m.passages())
    passages.push_back(&p);
  std::stable_sort(passages.begin(), passages.end(),
                   [](const Passage* x, const Passage* y) { return x->id < y->id; });
  JVal& jp = root["passages"] = JVal::arr();
  for (const Passage* p : passages)
  {
    JVal d = JVal::obj();
    d["id"] = JVal::str(p->id);
    d["name"] = JVal::str(p->name);
    d["levels"] = JVal::strings(p->levels);
    d["passage_type"] = JVal::str(p->passage_type);
    d["from"] = JVal::strOrNull(p->from_id);
    d["to"] = JVal::strOrNull(p->to_id);
    d["from_how"] = JVal::str(toString(p->from_how));
    d["to_how"] = JVal::str(toString(p->to_how));
    d["a"] = JVal::point(p->a);
    d["b"] = JVal::point(p->b);
    jp.a.push_back(d);
  }

  std::vector<const SemanticNode*> sem;
  for (const SemanticNode& s : m.semanticNodes())
    sem.push_back(&s);
  std::stable_sort(sem.begin(), sem.end(),
                   [](const SemanticNode* x, const SemanticNode* y) { return x->sid < y->sid; });
  JVal& js = root["semantic_nodes"] = JVal::arr();
  for (const SemanticNode* s : sem)
  {
    JVal d = JVal::obj();
    d["sid"] = JVal::str(s->sid);
    d["id"] = JVal::str(s->id);
    d["kind"] = JVal::str(toString(s->kind));
    d["label"] = JVal::str(s->label);
    d["observed"] = JVal::strings(s->observed);
    d["x"] = JVal::number(py::round4(s->x) + 0.0);
    d["y"] = JVal::number(py::round4(s->y) + 0.0);
    d["level"] = JVal::str(s->level);
    d["room"] = JVal::strOrNull(s->room_id);
    d["room_how"] = JVal::str(toString(s->room_how));
    js.a.push_back(d);
  }

  std::vector<std::vector<std::string>> edges;
  for (const GraphEdge& e : m.graphEdges())
  {
    std::string f = m.areas()[static_cast<size_t>(e.from_area)].id;
    std::string t = m.areas()[static_cast<size_t>(e.to_area)].id;
    if (t < f)
      std::swap(f, t);
    edges.push_back({ f, t, m.passages()[static_cast<size_t>(e.passage)].id });
  }
  std::sort(edges.begin(), edges.end());
  JVal& je = root["graph_edges"] = JVal::arr();
  for (const auto& e : edges)
    je.a.push_back(JVal::strings(e));

  JVal& rs = root["ref_stats"] = JVal::obj();
  rs["by_id"] = JVal::integer(m.refStats().by_id);
  rs["by_name"] = JVal::integer(m.refStats().by_name);
  rs["inferred"] = JVal::integer(m.refStats().inferred);
  rs["unresolved"] = JVal::integer(m.refStats().unresolved);

  JVal& wc = root["warning_codes"] = JVal::obj();
  for (const auto& kv : m.warningCodes())
    wc[kv.first] = JVal::integer(kv.second);

  std::string out;
  dump(root, 0, &out);
  out += "\n";
  return out;
}

std::string warningsJson(const Map& m)
{
  std::string out = "[";
  bool first = true;
  for (const MapWarning& w : m.warnings())
  {
    out += first ? "\n " : ",\n ";
    first = false;
    out += "{\"code\": " + py::jsonString(w.code) + ", \"element\": " + py::jsonString(w.element) +
           ", \"line\": " + (w.line > 0 ? std::to_string(w.line) : std::string("null")) +
           ", \"message\": " + py::jsonString(w.message) + "}";
  }
  out += first ? "]\n" : "\n]\n";
  return out;
}

}  // namespace osmag
