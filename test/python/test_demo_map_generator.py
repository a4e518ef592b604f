"""tools/make_demo_map.py: the committed demo map files are what the layout data generates, and a broken layout
fails with a message naming the entry instead of writing a wrong map."""
import json
import os
import subprocess
import sys

import pytest

from conftest import REPO

TOOL = os.path.join(REPO, "tools", "make_demo_map.py")
LAYOUT = os.path.join(REPO, "tools", "demo_map", "layout.json")


def run(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=60)


@pytest.fixture(scope="module")
def layout():
    with open(LAYOUT, encoding="utf-8") as f:
        return json.load(f)


def test_committed_files_are_generated():
    r = run("--check")
    assert r.returncode == 0, r.stderr


def test_writes_all_three_files_elsewhere(tmp_path):
    out = [str(tmp_path / n) for n in ("m.osm", "q.json", "d.md")]
    r = run("--out", out[0], "--queries-out", out[1], "--doc-out", out[2])
    assert r.returncode == 0, r.stderr
    for got, ref in zip(out, ("demo_building.osm", "demo_building_queries.json", "demo_building.md")):
        with open(got, "rb") as f, open(os.path.join(REPO, "maps", ref), "rb") as g:
            assert f.read() == g.read(), ref


def _broken(tmp_path, layout, edit):
    d = json.loads(json.dumps(layout))
    edit(d)
    p = tmp_path / "layout.json"
    p.write_text(json.dumps(d), encoding="utf-8")
    out = tmp_path / "out.osm"
    r = run("--layout", str(p), "--out", str(out))
    assert r.returncode == 1
    assert not out.exists()
    assert "Traceback" not in r.stderr
    return r.stderr


def test_unknown_field_is_named(tmp_path, layout):
    err = _broken(tmp_path, layout, lambda d: d["passages"][3].update(widht=1.0))
    assert "passages[3]" in err and "widht" in err


def test_unknown_shape_is_named(tmp_path, layout):
    def edit(d):
        a = next(i for i, a in enumerate(d["areas"]) if "shape" in a)
        d["areas"][a]["shape"] = "L_NOPE"
    err = _broken(tmp_path, layout, edit)
    assert "L_NOPE" in err and "unknown shape" in err and "areas[" in err


def test_object_outside_its_room_fails(tmp_path, layout):
    def edit(d):
        o = next(o for o in d["objects"] if o["name"] == "kettle")
        o["u"] = 25.0   # in the meeting room, not the kitchen
    err = _broken(tmp_path, layout, edit)
    assert "outside its room 'kitchen'" in err


def test_door_off_the_wall_fails(tmp_path, layout):
    def edit(d):
        p = next(p for p in d["passages"] if p["from"] == "pantry")
        p["a"], p["b"] = [10.5, 12.0], [11.4, 12.0]   # 0.5 m inside the pantry wall
    err = _broken(tmp_path, layout, edit)
    assert "layout check failed" in err


def test_rooms_must_tile_the_floor(tmp_path, layout):
    def edit(d):
        a = next(a for a in d["areas"] if a["name"] == "office 101")
        a["rect"] = [15, 0, 18.5, 7]   # leaves a 0.5 m gap before the robotics lab
    err = _broken(tmp_path, layout, edit)
    assert "level 1" in err


def test_unreadable_layout(tmp_path):
    p = tmp_path / "layout.json"
    p.write_text("{not json", encoding="utf-8")
    r = run("--layout", str(p), "--out", str(tmp_path / "o.osm"))
    assert r.returncode == 1 and "not valid JSON" in r.stderr and "Traceback" not in r.stderr
