"""The C++ tools' output check (src/tools/tool_outputs.h), through `osmag render` and `osmag plan`: an output that is
the map (also through a link), two outputs that are one file (levels whose names differ only where the file name
joins them), a directory or a missing directory is refused with one line before anything is written, and the
input is unchanged.  Skipped when the binaries are not built."""
import hashlib
import os
import subprocess
import sys

import pytest

from conftest import DEMO_MAP, REPO
from osmag_llm.cli.native import find_binary

OSMAG = [sys.executable, os.path.join(REPO, "scripts", "osmag")]


def run(*args):
    return subprocess.run(OSMAG + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


@pytest.fixture
def demo(tmp_path):
    path = tmp_path / "m.osm"
    path.write_bytes(open(DEMO_MAP, "rb").read())
    return str(path)


def refused(r, code, *words):
    lines = r.stderr.strip().splitlines()
    assert r.returncode == code and len(lines) == 1, r.stderr
    for w in words:
        assert w in lines[0], lines[0]


@pytest.mark.skipif(find_binary("osmag_render") is None, reason="osmag_render is not built")
def test_render_never_writes_over_its_map(demo, tmp_path):
    before = digest(demo)
    refused(run("render", demo, "--level", "1", "--out", str(tmp_path / "r"), "--png", demo), 1,
            "--png", "is the map (an input)")
    os.symlink(demo, str(tmp_path / "alias.yaml"))          # PREFIX.yaml is the map through a link
    refused(run("render", demo, "--level", "1", "--out", str(tmp_path / "alias")), 1, "alias.yaml", "is the map")
    assert digest(demo) == before
    assert sorted(os.listdir(str(tmp_path))) == ["alias.yaml", "m.osm"]      # nothing written, no temp file


@pytest.mark.skipif(find_binary("osmag_render") is None, reason="osmag_render is not built")
def test_render_refuses_outputs_that_are_one_file(demo, tmp_path):
    out = str(tmp_path / "r")
    refused(run("render", demo, "--level", "1", "--out", out, "--png", out + ".pgm"), 1, "is also written as --out")
    # levels 'a/b' and 'a_b' would both write o_a_b.pgm: refused before the first is written
    text = open(demo, encoding="utf-8").read()
    assert "k='level' v='2'" in text
    two = tmp_path / "levels.osm"
    two.write_text(text.replace("k='level' v='1'", "k='level' v='a/b'").replace("k='level' v='2'", "k='level' v='a_b'"),
                   encoding="utf-8")
    refused(run("render", str(two), "--all-levels", "--out", str(tmp_path / "o")), 1, "o_a_b.pgm",
            "is also written as --out (level a/b)")
    assert sorted(os.listdir(str(tmp_path))) == ["levels.osm", "m.osm"]


@pytest.mark.skipif(find_binary("osmag_render") is None, reason="osmag_render is not built")
def test_render_refuses_a_directory_or_a_missing_one(demo, tmp_path):
    refused(run("render", demo, "--level", "1", "--out", str(tmp_path) + "/"), 1, "needs a file name")
    refused(run("render", demo, "--level", "1", "--out", str(tmp_path / "no" / "x")), 1, "no directory")
    r = run("render", demo, "--level", "1", "--out", str(tmp_path / "fine"))
    assert r.returncode == 0 and os.path.isfile(str(tmp_path / "fine.pgm")), r.stderr


@pytest.mark.skipif(find_binary("osmag_plan") is None, reason="osmag_plan is not built")
def test_plan_png_is_checked_before_the_plan(demo, tmp_path):
    before = digest(demo)
    refused(run("plan", demo, "--level", "1", "--from", "1,1", "--to", "2,2", "--png", demo), 2, "must end in .png")
    refused(run("plan", demo, "--level", "1", "--from", "1,1", "--to", "2,2", "--png", str(tmp_path / "x.jpg")), 2,
            "must end in .png")
    os.symlink(demo, str(tmp_path / "m.png"))
    refused(run("plan", demo, "--level", "1", "--from", "1,1", "--to", "2,2", "--png", str(tmp_path / "m.png")), 2,
            "is the map (an input)")
    assert digest(demo) == before
