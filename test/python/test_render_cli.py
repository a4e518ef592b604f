"""`osmag render` (the C++ binary osmag_render behind the Python CLI): map_server files, printed counts and
timings, every level, closed passages, clear errors.  Skipped when osmag_render is not built."""
import os
import subprocess
import sys

import pytest

from conftest import DATA, DEMO_MAP, REPO
from osmag_llm.cli.native import find_binary

OSMAG = [sys.executable, os.path.join(REPO, "scripts", "osmag")]
FIXTURE = os.path.join(DATA, "render", "two_levels.osm")

pytestmark = pytest.mark.skipif(find_binary("osmag_render") is None, reason="osmag_render is not built")


def run(*args):
    return subprocess.run(OSMAG + ["render"] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True)


def read_pgm(path):
    with open(path, "rb") as f:
        raw = f.read()
    parts = []
    pos = 0
    while len(parts) < 4:
        while raw[pos:pos + 1].isspace():
            pos += 1
        if raw[pos:pos + 1] == b"#":
            pos = raw.index(b"\n", pos) + 1
            continue
        end = pos
        while not raw[end:end + 1].isspace():
            end += 1
        parts.append(raw[pos:end])
        pos = end
    w, h = int(parts[1]), int(parts[2])
    return w, h, raw[pos + 1:pos + 1 + w * h]


def pixel(w, h, pix, origin, res, x, y):
    """map_server convention: the first image row is the north edge."""
    i = int((x - origin[0]) // res)
    j = int((y - origin[1]) // res)
    return pix[(h - 1 - j) * w + i]


def test_render_writes_map_server_files(tmp_path):
    out = str(tmp_path / "lvl1")
    r = run(FIXTURE, "--level", "1", "--resolution", "0.05", "--out", out)
    assert r.returncode == 0, r.stderr
    assert "221 x 81 cells" in r.stdout
    for word in ("occupied", "free", "unknown", "parse", "render", "ms"):
        assert word in r.stdout
    with open(out + ".yaml") as f:
        meta = dict(line.split(":", 1) for line in f.read().splitlines() if ":" in line)
    assert meta["image"].strip() == "lvl1.pgm"
    assert float(meta["resolution"]) == pytest.approx(0.05)
    origin = [float(v) for v in meta["origin"].strip(" []").split(",")]
    assert origin[:2] == pytest.approx([-0.5, -0.5])
    assert meta["mode"].strip() == "trinary"
    w, h, pix = read_pgm(out + ".pgm")
    assert (w, h) == (221, 81)
    assert pixel(w, h, pix, origin, 0.05, 3.0, 2.5) == 254      # west room: free
    assert pixel(w, h, pix, origin, 0.05, 4.0, 0.5) == 0        # wall west / east
    assert pixel(w, h, pix, origin, 0.05, 4.0, 1.47) == 254     # door D1
    assert pixel(w, h, pix, origin, 0.05, 1.5, 1.5) == 0        # the table
    assert pixel(w, h, pix, origin, 0.05, -0.3, -0.3) == 205    # outside: unknown


def test_render_options_change_the_grid(tmp_path):
    base = str(tmp_path / "a")
    closed = str(tmp_path / "b")
    assert run(FIXTURE, "--level", "1", "--out", base).returncode == 0
    r = run(FIXTURE, "--level", "1", "--out", closed, "--closed", "D1", "--furniture", "ignore", "--outside", "free")
    assert r.returncode == 0, r.stderr
    assert "(1 closed)" in r.stdout
    w, h, pix = read_pgm(closed + ".pgm")
    assert pixel(w, h, pix, (-0.5, -0.5), 0.05, 4.0, 1.47) == 0      # door shut
    assert pixel(w, h, pix, (-0.5, -0.5), 0.05, 1.5, 1.5) == 254     # furniture ignored
    assert pixel(w, h, pix, (-0.5, -0.5), 0.05, -0.3, -0.3) == 254   # outside free


def test_render_all_levels_and_png(tmp_path):
    out = str(tmp_path / "demo")
    png = str(tmp_path / "img")
    r = run(DEMO_MAP, "--all-levels", "--out", out, "--png", png)
    assert r.returncode == 0, r.stderr
    for lv in ("1", "2"):
        assert os.path.isfile("%s_%s.pgm" % (out, lv)) and os.path.isfile("%s_%s.yaml" % (out, lv))
        with open("%s_%s.png" % (png, lv), "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert r.stdout.count("level ") == 2


def test_render_errors_are_one_line(tmp_path):
    out = str(tmp_path / "x")
    r = run(DEMO_MAP, "--out", out)
    assert r.returncode == 1 and "--level" in r.stderr and "levels (1;2)" in r.stderr
    r = run(DEMO_MAP, "--level", "7", "--out", out)
    assert r.returncode == 1 and "level '7' is not in" in r.stderr
    r = run(os.path.join(DATA, "errors", "not_xml.osm"), "--out", out)
    assert r.returncode == 1 and len(r.stderr.strip().splitlines()) == 1 and "not_xml.osm:" in r.stderr
    r = run(DEMO_MAP, "--level", "1", "--out", out, "--outside", "wall")
    assert r.returncode == 2 and "--outside" in r.stderr
    r = run(DEMO_MAP, "--level", "1", "--out", out, "--resolution", "0.001", "--max-cells", "1000")
    assert r.returncode == 1 and "max_cells" in r.stderr
    r = run("--help")
    assert r.returncode == 0 and "PREFIX.pgm" in r.stdout
