// CPython extension module osmag_map_native: what the Python map model (src/osmag_llm/map/native.py) takes from the
// C++ model where Python would spend its time once per XML element or per byte, with the C++ model's own code:
//
//   read(data: bytes, node_rec: type, way_rec: type) -> (nodes, ways) | None
//     The Python loader's records (src/osmag_llm/map/records.py) read by the C++ model's XML reader (xml_io.h).
//     nodes / ways: the root's <node> / <way> children in file order, as node_rec(id, lat, lon, tags, line, xy) and
//     way_rec(id, tags, refs, line) (tuple subclasses: records.NodeRec / WayRec), with the values
//     records_from_tree takes from an lxml tree: attribute values decoded (references, white space) and None when
//     absent, a <tag> without k skipped and its v "" when absent, a way's refs the ref of each <nd> child (None
//     without one), lines those of the end of each start tag; but lat / lon as float(text) when the text is a plain
//     decimal in range (every valid coordinate of an OSM file).  None when the C++ reader refuses the input (any
//     MapError): the caller then reads it with lxml, whose error messages are the Python model's.  The caller
//     decides which input reaches it (records.py: input the streaming reader can read exactly).
//   assign_ids(element_ids: list of str, keys: list of str, prefixes: list of str) -> list of str
//     stable_id.py assign_ids through the C++ model's assignStableIds (stable_id.h), the same ids.
//   self_intersecting(...), enu_many(...): compiled twins of Python functions (py_native_twins.cpp).
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <new>
#include <string>
#include <unordered_map>
#include <vector>

#include "osmag_llm/map/errors.h"
#include "osmag_llm/map/stable_id.h"
#include "py_native.h"
#include "pycompat.h"
#include "xml_io.h"

namespace
{

using osmag::detail::StrRef;
using osmag::detail::XmlDoc;
using osmag::detail::XmlElem;

/// An attribute value this long (bytes) is left to lxml: libxml2 refuses a start tag that reaches about 10 MB into
/// its input buffer, which depends on its buffering (xml_io.h); no map has such a value.
const size_t kDeclineAttrBytes = 1000000;

/// Owned references, released together.
class Refs
{
public:
  ~Refs()
  {
    for (auto& kv : keys_)
      Py_DECREF(kv.second);
  }
  /// A tag key as a str, one object per distinct key (a map has a few dozen keys and half a million tags).
  PyObject* key(const StrRef& s)
  {
    k_.assign(s.data, s.size);  // one buffer for every lookup: no allocation per tag
    auto it = keys_.find(k_);
    if (it != keys_.end())
    {
      Py_INCREF(it->second);
      return it->second;
    }
    PyObject* o = PyUnicode_DecodeUTF8(s.data, static_cast<Py_ssize_t>(s.size), "strict");
    if (o == nullptr)
      return nullptr;
    Py_INCREF(o);
    keys_.emplace(k_, o);
    return o;
  }

private:
  std::unordered_map<std::string, PyObject*> keys_;
  std::string k_;
};

PyObject* text(const StrRef& s)
{
  return PyUnicode_DecodeUTF8(s.data, static_cast<Py_ssize_t>(s.size), "strict");
}

/// The value of attribute `name`, or None (a new reference; nullptr on error).
PyObject* attr(const XmlDoc& doc, const XmlElem& e, const char* name)
{
  const StrRef* v = doc.get(e, name);
  if (v == nullptr)
    Py_RETURN_NONE;
  return text(*v);
}

/// Attribute `name` (lat or lon) as a float when it is a plain decimal within [-limit, limit]: the float Python's
/// float() makes of it (pycompat.h), so the loader's checks pass it as they pass the text.  Else as attr: its text
/// (which the loader's messages quote) or None.
PyObject* coordinate(const XmlDoc& doc, const XmlElem& e, const char* name, double limit)
{
  const StrRef* v = doc.get(e, name);
  double d = 0.0;
  if (v != nullptr && osmag::py::parsePlainDecimal(v->data, v->size, &d) && d >= -limit && d <= limit)
    return PyFloat_FromDouble(d);
  return attr(doc, e, name);
}

/// tags[k] = v for a <tag> child (k present); false on a Python error.
bool addTag(const XmlDoc& doc, const XmlElem& t, PyObject* tags, Refs* refs, PyObject* empty)
{
  const StrRef* k = doc.get(t, "k");
  if (k == nullptr)
    return true;
  const StrRef* v = doc.get(t, "v");
  PyObject* key = refs->key(*k);
  PyObject* val = v != nullptr ? text(*v) : (Py_INCREF(empty), empty);
  const bool ok = key != nullptr && val != nullptr && PyDict_SetItem(tags, key, val) == 0;
  Py_XDECREF(key);
  Py_XDECREF(val);
  return ok;
}

/// A new instance of the tuple subclass `type` holding `items` (stolen; all non-null), or nullptr.
PyObject* record(PyTypeObject* type, PyObject** items, Py_ssize_t n)
{
  PyObject* rec = type->tp_alloc(type, n);
  if (rec == nullptr)
  {
    for (Py_ssize_t i = 0; i < n; ++i)
      Py_DECREF(items[i]);
    return nullptr;
  }
  for (Py_ssize_t i = 0; i < n; ++i)
    PyTuple_SET_ITEM(rec, i, items[i]);
  return rec;
}

/// Appends the record of one <node> or <way> element; false on a Python error.
bool addElement(const XmlDoc& doc, const XmlElem& el, bool is_node, PyTypeObject* node_t, PyTypeObject* way_t,
                PyObject* nodes, PyObject* ways, Refs* refs, PyObject* empty)
{
  PyObject* tags = PyDict_New();
  PyObject* nds = is_node ? nullptr : PyList_New(0);
  if (tags == nullptr || (!is_node && nds == nullptr))
  {
    Py_XDECREF(tags);
    Py_XDECREF(nds);
    return false;
  }
  bool ok = true;
  for (const XmlElem& c : doc.children(el))
  {
    if (c.name.is("tag"))
      ok = addTag(doc, c, tags, refs, empty);
    else if (!is_node && c.name.is("nd"))
    {
      PyObject* r = attr(doc, c, "ref");
      ok = r != nullptr && PyList_Append(nds, r) == 0;
      Py_XDECREF(r);
    }
    if (!ok)
      break;
  }
  PyObject* id = ok ? attr(doc, el, "id") : nullptr;
  PyObject* line = id != nullptr ? PyLong_FromLong(el.line) : nullptr;
  if (line == nullptr)
  {
    Py_XDECREF(id);
    Py_DECREF(tags);
    Py_XDECREF(nds);
    return false;
  }
  PyObject* rec;
  if (is_node)
  {
    PyObject* lat = coordinate(doc, el, "lat", 90.0);
    PyObject* lon = lat != nullptr ? coordinate(doc, el, "lon", 180.0) : nullptr;
    if (lon == nullptr)
    {
      Py_XDECREF(lat);
      Py_DECREF(id);
      Py_DECREF(tags);
      Py_DECREF(line);
      return false;
    }
    PyObject* xy = PyBool_FromLong(doc.get(el, "x") != nullptr && doc.get(el, "y") != nullptr);
    PyObject* items[] = {id, lat, lon, tags, line, xy};
    rec = record(node_t, items, 6);
  }
  else
  {
    PyObject* items[] = {id, tags, nds, line};
    rec = record(way_t, items, 4);
  }
  if (rec == nullptr)
    return false;
  const int err = PyList_Append(is_node ? nodes : ways, rec);
  Py_DECREF(rec);
  return err == 0;
}

bool isTupleType(PyObject* t)
{
  return PyType_Check(t) && PyType_IsSubtype(reinterpret_cast<PyTypeObject*>(t), &PyTuple_Type);
}

PyObject* read(PyObject*, PyObject* args)
{
  Py_buffer buf;
  PyObject* node_t;
  PyObject* way_t;
  if (!PyArg_ParseTuple(args, "y*OO:read", &buf, &node_t, &way_t))
    return nullptr;
  if (!isTupleType(node_t) || !isTupleType(way_t))
  {
    PyBuffer_Release(&buf);
    PyErr_SetString(PyExc_TypeError, "read: node_rec and way_rec must be tuple subclasses");
    return nullptr;
  }
  std::string data;
  XmlDoc doc;
  bool refused = false;
  bool no_memory = false;
  Py_BEGIN_ALLOW_THREADS
  try
  {
    data.assign(static_cast<const char*>(buf.buf), static_cast<size_t>(buf.len));
    doc = osmag::detail::parseXml(data, "<bytes>");
    for (const osmag::detail::XmlAttr& a : doc.attrs_)  // libxml2 may refuse a start tag this long ("Huge input
      refused = refused || a.value.size > kDeclineAttrBytes;  // lookup"): lxml decides
  }
  catch (const osmag::MapError&)
  {
    refused = true;
  }
  catch (const std::bad_alloc&)
  {
    no_memory = true;
  }
  catch (...)  // nothing may cross into the interpreter: lxml decides what the C++ reader could not read
  {
    refused = true;
  }
  Py_END_ALLOW_THREADS
  PyBuffer_Release(&buf);
  if (no_memory)
    return PyErr_NoMemory();
  if (refused)
    Py_RETURN_NONE;

  Refs refs;
  PyObject* nodes = PyList_New(0);
  PyObject* ways = PyList_New(0);
  PyObject* empty = PyUnicode_FromStringAndSize("", 0);
  bool ok = nodes != nullptr && ways != nullptr && empty != nullptr;
  for (const XmlElem& c : doc.children(doc.root()))
  {
    if (!ok)
      break;
    const bool is_node = c.name.is("node");
    if (is_node || c.name.is("way"))
      ok = addElement(doc, c, is_node, reinterpret_cast<PyTypeObject*>(node_t),
                      reinterpret_cast<PyTypeObject*>(way_t), nodes, ways, &refs, empty);
  }
  Py_XDECREF(empty);
  if (!ok)
  {
    Py_XDECREF(nodes);
    Py_XDECREF(ways);
    return nullptr;
  }
  PyObject* out = PyTuple_Pack(2, nodes, ways);
  Py_DECREF(nodes);
  Py_DECREF(ways);
  return out;
}

/// The UTF-8 of each str of `list` (n items) into `out`; false on a Python error.
bool utf8List(PyObject* list, Py_ssize_t n, std::vector<std::string>* out, const char* what)
{
  if (!PyList_Check(list) || PyList_GET_SIZE(list) != n)
  {
    PyErr_Format(PyExc_TypeError, "assign_ids: %s must be a list of %zd str", what, n);
    return false;
  }
  out->resize(static_cast<size_t>(n));
  for (Py_ssize_t i = 0; i < n; ++i)
  {
    Py_ssize_t size = 0;
    const char* utf8 = PyUnicode_AsUTF8AndSize(PyList_GET_ITEM(list, i), &size);
    if (utf8 == nullptr)
      return false;
    (*out)[static_cast<size_t>(i)].assign(utf8, static_cast<size_t>(size));
  }
  return true;
}

PyObject* assignIds(PyObject*, PyObject* args)
{
  PyObject *eids, *keys, *prefixes;
  if (!PyArg_ParseTuple(args, "O!OO:assign_ids", &PyList_Type, &eids, &keys, &prefixes))
    return nullptr;
  const Py_ssize_t n = PyList_GET_SIZE(eids);
  std::vector<std::string> e, k, p;
  if (!utf8List(eids, n, &e, "element_ids") || !utf8List(keys, n, &k, "keys") ||
      !utf8List(prefixes, n, &p, "prefixes"))
    return nullptr;
  std::vector<osmag::StableIdRequest> req(static_cast<size_t>(n));
  for (size_t i = 0; i < req.size(); ++i)
  {
    req[i].element_id = std::move(e[i]);
    req[i].key = std::move(k[i]);
    req[i].prefix = std::move(p[i]);
  }
  std::vector<std::string> ids;
  try
  {
    ids = osmag::assignStableIds(req);
  }
  catch (const std::bad_alloc&)
  {
    return PyErr_NoMemory();
  }
  catch (const std::exception& e)  // nothing may cross into the interpreter
  {
    PyErr_Format(PyExc_RuntimeError, "assign_ids: %s", e.what());
    return nullptr;
  }
  PyObject* out = PyList_New(n);
  if (out == nullptr)
    return nullptr;
  for (Py_ssize_t i = 0; i < n; ++i)
  {
    const std::string& id = ids[static_cast<size_t>(i)];
    PyObject* o = PyUnicode_DecodeUTF8(id.data(), static_cast<Py_ssize_t>(id.size()), "strict");
    if (o == nullptr)
    {
      Py_DECREF(out);
      return nullptr;
    }
    PyList_SET_ITEM(out, i, o);
  }
  return out;
}

PyMethodDef kMethods[] = {
    {"read", read, METH_VARARGS,
     "read(data, node_rec, way_rec) -> (nodes, ways) or None: the root's <node> / <way> records of an OSM "
     "file's bytes, read by the C++ model's XML reader; None when it refuses the input."},
    {"assign_ids", assignIds, METH_VARARGS,
     "assign_ids(element_ids, keys, prefixes) -> list of str: stable ids (stable_id.py assign_ids)."},
    {"self_intersecting", osmag::pynative::selfIntersecting, METH_VARARGS,
     "self_intersecting(rings, tol, small_ring) -> list of bool: checks.self_intersects of each ring."},
    {"enu_many", osmag::pynative::enuMany, METH_VARARGS,
     "enu_many(points, (ox, oy, oz, sin lon0, cos lon0, sin lat0, cos lat0, a, e2)) -> list of (x, y) or None: "
     "geo.LocalTangentPlane.forward_many, bit for bit."},
    {nullptr, nullptr, 0, nullptr}};

PyModuleDef kModule = {PyModuleDef_HEAD_INIT, "osmag_map_native",
                       "The Python map model's records, stable ids and two compiled twins (py_native.cpp).", -1,
                       kMethods, nullptr, nullptr, nullptr, nullptr};

}  // namespace

PyMODINIT_FUNC PyInit_osmag_map_native()
{
  return PyModule_Create(&kModule);
}
