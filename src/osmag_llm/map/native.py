"""The map model's compiled helpers: the C++ model's own code where Python would work once per XML element or per
byte (``src/lib/map/py_native.cpp``, the CPython extension module ``osmag_map_native``, built by catkin for the
interpreter it uses, beside the C++ binaries):

- :func:`read`: the loader's records read by the C++ model's XML reader (a 50,000-room map's 1.2 M elements in
  about 0.4 s, against 1.3-1.6 s for lxml's SAX pass calling Python once per element);
- :func:`assign_ids`: the stable ids (the C++ model's ``assignStableIds``);
- :func:`enu_many`: :meth:`.geo.LocalTangentPlane.forward_many`'s arithmetic, and :func:`self_intersecting`:
  :func:`.checks.self_intersects`' tests, the same operations in the same order on the same libm.

The model works without them, the same to the bit (pure Python and lxml: a Python without the module, such as
another interpreter's, or ``OSMAG_NATIVE=0`` in the environment); ``test_map_native.py`` compares both ways.
"""
import importlib.machinery
import importlib.util
import os
from typing import List, Optional

from .. import resources

MODULE = "osmag_map_native"
#: set to 0 for the pure-Python model (comparisons, a suspected bug in the compiled one)
ENV = "OSMAG_NATIVE"
#: batches larger than this go to the module (for fewer items, looking it up and converting costs more)
MIN_BATCH = 64

_loaded = False
_module = None


def module():
    """The extension module for this interpreter, or None (not built, another interpreter's, switched off)."""
    global _loaded, _module
    if os.environ.get(ENV, "1").strip() == "0":
        return None
    if not _loaded:
        _loaded = True
        _module = _load()
    return _module


def _load():
    for d in resources.binary_dirs():
        for suffix in importlib.machinery.EXTENSION_SUFFIXES[:1]:       # this interpreter's ABI tag only
            path = os.path.join(d, MODULE + suffix)
            if os.path.isfile(path):
                try:
                    loader = importlib.machinery.ExtensionFileLoader(MODULE, path)
                    spec = importlib.util.spec_from_file_location(MODULE, path, loader=loader)
                    mod = importlib.util.module_from_spec(spec)
                    loader.exec_module(mod)
                    return mod
                except ImportError:
                    continue              # a stale build for another library version: the next one, or lxml
    return None


def _call(name: str, *args):
    """``module().<name>(*args)``, or None without the module."""
    mod = module()
    return None if mod is None else getattr(mod, name)(*args)


def read(data: bytes, node_rec, way_rec) -> Optional[tuple]:
    """``(nodes, ways)`` of the root's ``<node>`` / ``<way>`` children, or None (no module, or input the C++
    reader refuses: lxml then reads it and reports its errors)."""
    return _call("read", data, node_rec, way_rec)


def assign_ids(element_ids: List[str], keys: List[str], prefixes: List[str]) -> Optional[List[str]]:
    """:func:`.stable_id.assign_ids` of these parallel lists (element ids ASCII: C++ reads only ASCII digits as
    numbers), or None (no module)."""
    return _call("assign_ids", element_ids, keys, prefixes)


def self_intersecting(rings: list, tol: float, small_ring: int) -> Optional[List[bool]]:
    """:func:`.checks.self_intersects` of each ring (lists of (x, y) tuples) with its constants, or None (no
    module)."""
    return _call("self_intersecting", rings, tol, small_ring)


def enu_many(lat_lon: list, constants: tuple) -> Optional[list]:
    """:meth:`.geo.LocalTangentPlane.forward_many` of ``lat_lon`` with its ``constants`` (origin ECEF, sin / cos of
    the origin's lon and lat, a, e2), or None (no module, or a value that is not finite)."""
    return _call("enu_many", lat_lon, constants)
