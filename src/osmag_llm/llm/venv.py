"""Make the workspace venv's pip packages importable from a rospy node started by roslaunch / rostest.

roslaunch runs node scripts with the system python (``/usr/bin/python3``: rospy, numpy from apt), while the pip
packages of this project (openai, onnxruntime, tokenizers, ...) live in ``.ws/venv`` — a venv of that same python
made with ``--system-site-packages``.  :func:`add_workspace_venv` appends that venv's site-packages to
``sys.path`` (after the system ones, so apt's numpy etc. keep precedence).  Nothing happens when the venv is absent
or its python version differs (e.g. on the robot, where packages are installed for the system python instead).

Venv location: ``$OSMAG_VENV``, else ``<package root>/.ws/venv``.
"""
import os
import site
import sys
from typing import Optional

from ..resources import find_resource


def workspace_venv() -> Optional[str]:
    env = os.environ.get("OSMAG_VENV")
    if env:
        return env if os.path.isdir(env) else None
    return find_resource(os.path.join(".ws", "venv"), "dir")


def add_workspace_venv() -> Optional[str]:
    """Append the venv's site-packages to ``sys.path``; returns the directory added (None when nothing was)."""
    if sys.prefix != sys.base_prefix:
        return None  # already running inside a venv
    venv = workspace_venv()
    if venv is None:
        return None
    sp = os.path.join(venv, "lib", "python%d.%d" % sys.version_info[:2], "site-packages")
    if not os.path.isdir(sp) or sp in sys.path:
        return None
    site.addsitedir(sp)
    return sp
