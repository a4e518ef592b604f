"""Where the package's files are: one place that knows the package roots (``config/prompts``, ``.ws/venv``,
``.ws/models``, ``launch/``, the C++ binaries' directory are all found through it).

Roots, best first:
  1. the source tree: two directories above this file (``src/osmag_llm/resources.py``); the catkin devel space's
     ``osmag_llm`` package extends its path to ``src/osmag_llm``, so this also holds when run from ``devel``;
  2. the install space: ``<prefix>/share/osmag_llm`` beside ``<prefix>/lib/python3/dist-packages/osmag_llm``;
  3. what ``rospkg`` reports for ``osmag_llm`` (only when ROS is there and ``use_rospkg``; never required).

ROS-free: rospkg is imported lazily, and its absence is not an error.
"""
import os
from typing import Iterator, List, Optional

PACKAGE = "osmag_llm"
_HERE = os.path.dirname(os.path.realpath(__file__))  # real path: the workspace links each entry
#: ``BIN_ENV`` names a directory holding the C++ binaries (``osmag_render``, ``osmag_plan``, ...)
BIN_ENV = "OSMAG_LLM_BIN_DIR"


def source_root() -> str:
    """The repository (source tree) root this module was loaded from."""
    return os.path.normpath(os.path.join(_HERE, "..", ".."))


def _rospkg_root() -> Optional[str]:
    try:
        import rospkg  # ROS 1 packaging; absent on a ROS-free install
        return rospkg.RosPack().get_path(PACKAGE)
    except Exception:  # noqa: BLE001 (rospkg absent, or it does not know the package)
        return None


def _roots(use_rospkg: bool) -> Iterator[str]:
    """The roots in order; rospkg (slow: it crawls ROS_PACKAGE_PATH) is asked only when the others are used up."""
    yield source_root()
    yield os.path.normpath(os.path.join(_HERE, "..", "..", "..", "..", "share", PACKAGE))
    if use_rospkg:
        r = _rospkg_root()
        if r:
            yield os.path.normpath(r)


def package_roots(use_rospkg: bool = True) -> List[str]:
    """Candidate package roots, best first (see the module doc); duplicates removed."""
    out = []  # type: List[str]
    for r in _roots(use_rospkg):
        if r not in out:
            out.append(r)
    return out


def find_root(relpath: str, kind: str = "any", use_rospkg: bool = True) -> Optional[str]:
    """The first package root holding ``<root>/<relpath>`` (``kind``: "file", "dir" or "any"), else None."""
    if kind not in ("file", "dir", "any"):
        raise ValueError("find_root: kind must be file, dir or any, not %r" % kind)
    test = {"file": os.path.isfile, "dir": os.path.isdir, "any": os.path.exists}[kind]
    for root in _roots(use_rospkg):
        if test(os.path.join(root, relpath)):
            return root
    return None


def find_resource(relpath: str, kind: str = "any", use_rospkg: bool = True) -> Optional[str]:
    """``<root>/<relpath>`` for the first root where it exists (see :func:`find_root`), else None."""
    root = find_root(relpath, kind, use_rospkg)
    return None if root is None else os.path.join(root, relpath)


def resource_path(relpath: str, kind: str = "any", use_rospkg: bool = True) -> str:
    """Like :func:`find_resource`, but the source-tree path when it exists nowhere (for defaults and messages)."""
    return find_resource(relpath, kind, use_rospkg) or os.path.join(source_root(), relpath)


def binary_dirs() -> List[str]:
    """Directories that may hold the C++ binaries, best first: ``$OSMAG_LLM_BIN_DIR``,
    ``<each $CMAKE_PREFIX_PATH entry>/lib/osmag_llm``, the checkout's ``.ws/catkin/devel/lib/osmag_llm``."""
    out = []
    if os.environ.get(BIN_ENV):
        out.append(os.environ[BIN_ENV])
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            out.append(os.path.join(prefix, "lib", PACKAGE))
    out.append(os.path.join(source_root(), ".ws", "catkin", "devel", "lib", PACKAGE))
    return out


def find_binary(name: str) -> Optional[str]:
    """The first executable ``name`` in :func:`binary_dirs`, else None."""
    for d in binary_dirs():
        p = os.path.join(d, name)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    return None
