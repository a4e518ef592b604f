"""Dispatch of ``osmag`` subcommands implemented in C++ (``render``, ``plan``, ...) to their catkin binaries."""
import subprocess
import sys
from typing import List

from ..resources import BIN_ENV, find_binary  # noqa: F401 (find_binary: also imported from here)


def run_native(subcommand: str, binary: str, args: List[str]) -> int:
    exe = find_binary(binary)
    if exe is None:
        sys.stderr.write("osmag %s: the C++ binary '%s' is not built (looked in $%s, $CMAKE_PREFIX_PATH/lib/"
                         "osmag_llm and .ws/catkin/devel/lib/osmag_llm). Build with `make build` or source your "
                         "catkin workspace's setup.bash.\n" % (subcommand, binary, BIN_ENV))
        return 2
    return subprocess.call([exe] + args)
