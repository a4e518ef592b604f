// The compiled twins of two functions of the Python map model (the module osmag_map_native, py_native.cpp): the
// same operations in the same order on the same libm, so that their results are Python's bit for bit
// (test/python/test_map_native.py compares them).  The target is compiled with -ffp-contract=off: no multiply-add
// is fused (aarch64 fuses by default).
//
//   self_intersecting(rings: list of lists of (x, y) float tuples, tol, small_ring) -> list of bool
//     checks.py self_intersects of each ring, the same arithmetic in the same order (bit for bit; pow(x, 0.5) is
//     Python's ** 0.5), the same sweep for rings of more than small_ring vertices.
//   enu_many(points: list of (lat, lon) float tuples, constants: 9 floats) -> list of (x, y) | None
//     src/osmag_llm/map/geo.py LocalTangentPlane.forward_many, the same operations in the same order on the same
//     libm (bit for bit; the target is compiled with -ffp-contract=off so no multiply-add is fused); None when a
//     value is not finite (Python's math.sin raises there).
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <vector>

#include "py_native.h"

namespace osmag
{
namespace pynative
{
namespace
{

// ---- checks.py self_intersects
struct Pt
{
  double x, y;
};

/// checks._side: the signed distance of c from the line a->b, 0 for a degenerate edge.
double side(const Pt& a, const Pt& b, const Pt& c)
{
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double n = std::pow(dx * dx + dy * dy, 0.5);
  if (n == 0.0)
    return 0.0;
  return (dx * (c.y - a.y) - dy * (c.x - a.x)) / n;
}

bool cross(const Pt& p1, const Pt& p2, const Pt& q1, const Pt& q2, double tol)
{
  const double d1 = side(p1, p2, q1), d2 = side(p1, p2, q2);
  if (!((d1 > tol && d2 < -tol) || (d1 < -tol && d2 > tol)))
    return false;
  const double d3 = side(q1, q2, p1), d4 = side(q1, q2, p2);
  return (d3 > tol && d4 < -tol) || (d3 < -tol && d4 > tol);
}

bool selfIntersects(const std::vector<Pt>& poly, double tol, size_t small_ring)
{
  const size_t n = poly.size();
  if (n < 4)
    return false;
  if (n <= small_ring)
  {
    for (size_t i = 0; i + 2 < n; ++i)
      for (size_t j = i + 2; j < (i ? n : n - 1); ++j)
        if (cross(poly[i], poly[i + 1], poly[j], poly[(j + 1) % n], tol))
          return true;
    return false;
  }
  struct Edge
  {
    double x0, x1;
    size_t i;
  };
  std::vector<Edge> edges(n);
  for (size_t i = 0; i < n; ++i)
  {
    const Pt &a = poly[i], &b = poly[(i + 1) % n];
    edges[i] = {std::min(a.x, b.x), std::max(a.x, b.x), i};
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    return a.x0 != b.x0 ? a.x0 < b.x0 : (a.x1 != b.x1 ? a.x1 < b.x1 : a.i < b.i);  // Python's tuple order
  });
  for (size_t k = 0; k < n; ++k)
    for (size_t m = k + 1; m < n; ++m)
    {
      if (edges[m].x0 > edges[k].x1)
        break;
      const size_t i = edges[k].i, j = edges[m].i;
      const size_t d = i > j ? i - j : j - i;
      if (d == 1 || d == n - 1)
        continue;
      if (cross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n], tol))
        return true;
    }
  return false;
}

/// The (x, y) tuples of `ring` into `out`; false on a Python error (TypeError for anything else).
bool points(PyObject* ring, std::vector<Pt>* out)
{
  if (!PyList_Check(ring))
  {
    PyErr_SetString(PyExc_TypeError, "self_intersecting: each ring must be a list of (x, y) tuples");
    return false;
  }
  const Py_ssize_t n = PyList_GET_SIZE(ring);
  out->resize(static_cast<size_t>(n));
  for (Py_ssize_t i = 0; i < n; ++i)
  {
    PyObject* p = PyList_GET_ITEM(ring, i);
    if (!PyTuple_Check(p) || PyTuple_GET_SIZE(p) != 2)
    {
      PyErr_SetString(PyExc_TypeError, "self_intersecting: each point must be an (x, y) tuple");
      return false;
    }
    Pt& q = (*out)[static_cast<size_t>(i)];
    q.x = PyFloat_AsDouble(PyTuple_GET_ITEM(p, 0));
    if (q.x == -1.0 && PyErr_Occurred())
      return false;
    q.y = PyFloat_AsDouble(PyTuple_GET_ITEM(p, 1));
    if (q.y == -1.0 && PyErr_Occurred())
      return false;
  }
  return true;
}

}  // namespace

PyObject* selfIntersecting(PyObject*, PyObject* args)
{
  PyObject* rings;
  double tol;
  Py_ssize_t small_ring;
  if (!PyArg_ParseTuple(args, "O!dn:self_intersecting", &PyList_Type, &rings, &tol, &small_ring))
    return nullptr;
  const Py_ssize_t n = PyList_GET_SIZE(rings);
  PyObject* out = PyList_New(n);
  if (out == nullptr)
    return nullptr;
  std::vector<Pt> poly;
  try
  {
    for (Py_ssize_t i = 0; i < n; ++i)
    {
      if (!points(PyList_GET_ITEM(rings, i), &poly))
      {
        Py_DECREF(out);
        return nullptr;
      }
      PyObject* b = selfIntersects(poly, tol, small_ring < 0 ? 0 : static_cast<size_t>(small_ring)) ? Py_True
                                                                                                     : Py_False;
      Py_INCREF(b);
      PyList_SET_ITEM(out, i, b);
    }
  }
  catch (const std::bad_alloc&)  // a ring's vectors; nothing may cross into the interpreter
  {
    Py_DECREF(out);
    return PyErr_NoMemory();
  }
  return out;
}

namespace
{

/// The float of a tuple item (a float or an int, as Python's arithmetic takes them); false on a Python error.
bool number(PyObject* o, double* v)
{
  *v = PyFloat_AsDouble(o);
  return !(*v == -1.0 && PyErr_Occurred());
}

}  // namespace

PyObject* enuMany(PyObject*, PyObject* args)
{
  PyObject* pts;
  double ox, oy, oz, sl, cl, sp, cp, a, e2;
  if (!PyArg_ParseTuple(args, "O!(ddddddddd):enu_many", &PyList_Type, &pts, &ox, &oy, &oz, &sl, &cl, &sp, &cp, &a,
                        &e2))
    return nullptr;
  const double deg_to_rad = M_PI / 180.0;  // math.radians: x * (pi / 180)
  const Py_ssize_t n = PyList_GET_SIZE(pts);
  PyObject* out = PyList_New(n);
  if (out == nullptr)
    return nullptr;
  for (Py_ssize_t i = 0; i < n; ++i)
  {
    PyObject* p = PyList_GET_ITEM(pts, i);
    double lat, lon;
    if (!PyTuple_Check(p) || PyTuple_GET_SIZE(p) != 2)
    {
      Py_DECREF(out);
      PyErr_SetString(PyExc_TypeError, "enu_many: points must be (lat, lon) tuples");
      return nullptr;
    }
    if (!number(PyTuple_GET_ITEM(p, 0), &lat) || !number(PyTuple_GET_ITEM(p, 1), &lon))
    {
      Py_DECREF(out);
      return nullptr;
    }
    if (!std::isfinite(lat) || !std::isfinite(lon))
    {
      Py_DECREF(out);
      Py_RETURN_NONE;
    }
    // forward_many's lines, term by term in Python's (left to right) order
    const double phi = lat * deg_to_rad, lam = lon * deg_to_rad;
    const double sphi = std::sin(phi), cphi = std::cos(phi);
    const double nn = a / std::sqrt(1.0 - e2 * sphi * sphi);
    const double dx = nn * cphi * std::cos(lam) - ox;
    const double dy = nn * cphi * std::sin(lam) - oy;
    const double dz = nn * (1.0 - e2) * sphi - oz;
    const double x = -sl * dx + cl * dy;
    const double y = -sp * cl * dx - sp * sl * dy + cp * dz;
    PyObject* xy = Py_BuildValue("(dd)", x, y);
    if (xy == nullptr)
    {
      Py_DECREF(out);
      return nullptr;
    }
    PyList_SET_ITEM(out, i, xy);
  }
  return out;
}

}  // namespace pynative
}  // namespace osmag
