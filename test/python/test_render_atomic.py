"""osmag render writes its outputs atomically (issue #13).

Before (3ba84ba) PREFIX.pgm and PREFIX.yaml were rewritten in place: a kill mid-write destroyed the previous PGM and
left it beside a YAML of other parameters. Now (src/lib/render/grid_io.cpp) the order is: new PGM -> temp T; YAML
naming T -> PREFIX.yaml; second name of T -> PREFIX.pgm; YAML naming PREFIX.pgm -> PREFIX.yaml; T removed. The
fault hook OSMAG_RENDER_KILL_AT=<step> SIGKILLs osmag_render right after each step; after every kill the pair the
YAML names is the old render or the new one, complete; a later successful run removes the dead run's temp files.
"""
import os
import signal
import subprocess

import pytest

from conftest import DEMO_MAP
from test_map_agreement import DUMP, needs_cpp

RENDER = os.path.join(os.path.dirname(DUMP), "osmag_render") if DUMP else None


def _render(prefix, resolution, kill_at=None, png=None):
    env = dict(os.environ)
    env.pop("OSMAG_RENDER_KILL_AT", None)
    if kill_at is not None:
        env["OSMAG_RENDER_KILL_AT"] = str(kill_at)
    argv = [RENDER, DEMO_MAP, "--level", "1", "--resolution", str(resolution), "--out", prefix]
    if png:
        argv += ["--png", png]
    return subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, timeout=60).returncode


def _pair(prefix):
    """(yaml fields but image, the bytes of the PGM the YAML names)."""
    with open(prefix + ".yaml") as f:
        fields = dict(line.split(": ", 1) for line in f.read().splitlines())
    image = fields.pop("image")
    with open(os.path.join(os.path.dirname(prefix), image), "rb") as f:
        return fields, f.read()


@pytest.fixture(scope="module")
def references(tmp_path_factory):
    d = tmp_path_factory.mktemp("ref")
    assert _render(str(d / "old"), 0.05) == 0 and _render(str(d / "new"), 0.2) == 0
    return _pair(str(d / "old")), _pair(str(d / "new"))


@needs_cpp
@pytest.mark.parametrize("step", [1, 2, 3, 4, 5])
def test_kill_at_each_step_leaves_a_consistent_pair(tmp_path, references, step):
    old, new = references
    prefix = str(tmp_path / "m")
    assert _render(prefix, 0.05) == 0
    rc = _render(prefix, 0.2, kill_at=step)
    assert rc == -signal.SIGKILL
    got = _pair(prefix)
    assert got == old or got == new, "after a kill at step %d the YAML names a PGM of another render" % step
    if step >= 2:
        assert got == new           # from step 2 on the YAML names the new, complete PGM
    assert _render(prefix, 0.2) == 0 and _pair(prefix) == new
    left = [f for f in os.listdir(str(tmp_path)) if ".osmag-tmp." in f]
    assert left == [], left        # the killed run's temp files are gone after the next successful run


@needs_cpp
def test_outputs_never_written_in_place(tmp_path):
    prefix = str(tmp_path / "m")
    assert _render(prefix, 0.05, png=prefix + ".png") == 0
    files = {}
    for ext in (".pgm", ".yaml", ".png"):   # the old files, held open: an in-place rewrite would change them
        f = open(prefix + ext, "rb")
        files[ext] = (f, f.read())
    assert _render(prefix, 0.1, png=prefix + ".png") == 0
    for ext, (f, before) in files.items():
        f.seek(0)
        assert f.read() == before, ext
        f.close()
        with open(prefix + ext, "rb") as g:
            assert g.read() != before, ext
    assert sorted(os.listdir(str(tmp_path))) == ["m.pgm", "m.png", "m.yaml"]
