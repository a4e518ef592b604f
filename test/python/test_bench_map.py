"""bench/make_bench_map.py: the building layout (size, 3-node passages, references by id or name, determinism) and
the classic map unchanged in shape."""
import os
import subprocess
import sys

import pytest

from conftest import REPO
from osmag_llm.map import load_map

SCRIPT = os.path.join(REPO, "bench", "make_bench_map.py")


def _make(tmp_path, name, *args):
    out = str(tmp_path / name)
    r = subprocess.run([sys.executable, SCRIPT, out] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return out


def test_building_layout(tmp_path):
    a = _make(tmp_path, "a.osm", "--rooms", "150", "--levels", "2")
    m = load_map(a)
    rooms = [x for x in m.areas.values() if not x.is_structure and x.name[:1].isdigit()]
    assert len(rooms) == 150 and m.levels() == ["1", "2"]
    x0, y0, x1, y1 = m.bbox()
    assert (x1 - x0) * (y1 - y0) / 0.05 ** 2 >= 10e6              # >= 10 M cells per level at 0.05 m
    sizes = sorted(r.area_m2 for r in rooms)
    assert sizes[-1] > 4 * sizes[0]                                # varied room sizes
    assert m.warning_codes().get("passage_extra_nodes", 0) >= 20  # 3-node passages
    assert m.ref_stats.as_dict()["by_name"] > 300 and m.ref_stats.as_dict()["unresolved"] == 0
    ids = load_map(_make(tmp_path, "b.osm", "--rooms", "150", "--levels", "2", "--refs", "id"))
    assert ids.ref_stats.as_dict()["by_id"] > 300 and ids.ref_stats.as_dict()["by_name"] == 0
    assert open(a, "rb").read() == open(_make(tmp_path, "c.osm", "--rooms", "150", "--levels", "2"), "rb").read()
    assert open(a, "rb").read() != open(_make(tmp_path, "d.osm", "--rooms", "150", "--levels", "2", "--seed", "1"),
                                         "rb").read()


def test_classic_and_bad_flags(tmp_path):
    m = load_map(_make(tmp_path, "classic.osm"))
    assert len(m.areas) == 150 and m.levels() == ["1", "2"]
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "x.osm"), "--rooms", "0"], stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=60)
    assert r.returncode == 2 and "--rooms" in r.stderr and not os.path.exists(str(tmp_path / "x.osm"))


@pytest.mark.skipif(not os.path.exists("/usr/bin/python3"), reason="no /usr/bin/python3")
def test_runs_under_system_python(tmp_path):
    out = str(tmp_path / "s.osm")
    r = subprocess.run(["/usr/bin/python3", SCRIPT, out, "--rooms", "20", "--levels", "1"], stdout=subprocess.PIPE,
                       universal_newlines=True, timeout=60)
    assert r.returncode == 0 and "areas" in r.stdout
