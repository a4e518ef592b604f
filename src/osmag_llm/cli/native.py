"""Dispatch of ``osmag`` subcommands implemented in C++ (``render``, ``plan``, ...) to their catkin binaries."""
import os
import subprocess
import sys
from typing import List, Optional

BIN_ENV = "OSMAG_LLM_BIN_DIR"


def _candidates() -> List[str]:
    out = []
    if os.environ.get(BIN_ENV):
        out.append(os.environ[BIN_ENV])
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            out.append(os.path.join(prefix, "lib", "osmag_llm"))
    repo = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
    out.append(os.path.join(repo, ".ws", "catkin", "devel", "lib", "osmag_llm"))
    return out


def find_binary(name: str) -> Optional[str]:
    for d in _candidates():
        p = os.path.join(d, name)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    return None


def run_native(subcommand: str, binary: str, args: List[str]) -> int:
    exe = find_binary(binary)
    if exe is None:
        sys.stderr.write("osmag %s: the C++ binary '%s' is not built (looked in $%s, $CMAKE_PREFIX_PATH/lib/"
                         "osmag_llm and .ws/catkin/devel/lib/osmag_llm). Build with `make build` or source your "
                         "catkin workspace's setup.bash.\n" % (subcommand, binary, BIN_ENV))
        return 2
    return subprocess.call([exe] + args)
