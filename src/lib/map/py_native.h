// Private to src/lib/map: the functions of the CPython module osmag_map_native (py_native.cpp) defined in other
// files.
#ifndef OSMAG_LLM_MAP_PY_NATIVE_H
#define OSMAG_LLM_MAP_PY_NATIVE_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>

namespace osmag
{
namespace pynative
{

/// self_intersecting(rings, tol, small_ring) (py_native_twins.cpp)
PyObject* selfIntersecting(PyObject* self, PyObject* args);
/// enu_many(points, constants) (py_native_twins.cpp)
PyObject* enuMany(PyObject* self, PyObject* args);

}  // namespace pynative
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_PY_NATIVE_H
