"""`rosrun osmag_llm <node>` in the repository's own workspace (issue #13).

Before (3ba84ba) .ws/catkin/src/osmag_llm was a link to the whole repository, which holds .ws itself: rosrun's
`find -L` looped through it ("File system loop detected") and offered 9 copies of each Python node. Now
tools/setup.sh links each top-level entry but .ws and .git, so rosrun sees the devel relay and the source script,
a pair it resolves by itself."""
import os
import shutil
import subprocess

import pytest

from conftest import REPO

WS = os.path.join(REPO, ".ws", "catkin")
SETUP = os.path.join(WS, "devel", "setup.bash")
pytestmark = pytest.mark.skipif(not os.path.isfile(SETUP) or shutil.which("rosrun", path="/usr/bin:/opt/ros/noetic/bin")
                                is None, reason="needs the built workspace (.ws/catkin/devel) and rosrun")


def test_workspace_package_does_not_contain_the_workspace():
    pkg = os.path.join(WS, "src", "osmag_llm")
    assert not os.path.islink(pkg) and os.path.isdir(pkg)
    assert not os.path.lexists(os.path.join(pkg, ".ws"))
    for name in ("package.xml", "CMakeLists.txt", "scripts", "src", "launch"):
        assert os.path.realpath(os.path.join(pkg, name)) == os.path.realpath(os.path.join(REPO, name))


@pytest.mark.parametrize("node", ["run_sim_demo", "osmag_dump"])
def test_rosrun_finds_one_node(node, tmp_path):
    cmd = "source %s && cd %s && rosrun osmag_llm %s --help" % (SETUP, tmp_path, node)
    env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
    r = subprocess.run(["bash", "-c", cmd], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, timeout=60, env=env)
    out = r.stdout.decode("utf-8", "replace")
    assert "non-unique" not in out and "loop" not in out, out
    assert r.returncode == 0 and "usage: %s" % node in out, out
