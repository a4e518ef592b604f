"""osmag benchmark make: determinism (processes, PYTHONHASHSEED, Python 3.8 vs 3.11), ground truth against the
written map and the simulator's world, output refusals, independence from the retriever."""
import ast
import glob
import hashlib
import json
import os
import subprocess
import sys

import pytest

from conftest import DEMO_MAP, REPO
from osmag_llm.benchmark import BenchmarkError, make_benchmark, write_benchmark
from osmag_llm.evaluation.metrics import label_matches
from osmag_llm.evaluation.queries import check_against_map, load_queries
from osmag_llm.map import load_map

SHARED = os.path.join(os.path.dirname(REPO), "shared", "maps", "shanghaitech_d2_1_2F_3F.osm")
VENV38 = os.path.join(REPO, ".ws", "venv38", "bin", "python")
VENV = os.path.join(REPO, ".ws", "venv", "bin", "python")
_GEN = ("import hashlib, sys; sys.path.insert(0, %r)\n"
        "from osmag_llm.benchmark import make_benchmark\n"
        "b = make_benchmark(%r, %d, per_kind=8)\n"
        "print(';'.join('%%s=%%s' %% (n, hashlib.sha256(d).hexdigest()) for n, d in b.files.items()))\n")


def _digest(b):
    return ";".join("%s=%s" % (n, hashlib.sha256(d).hexdigest()) for n, d in b.files.items())


def _in_process(python, seed, hashseed):
    env = dict(os.environ, PYTHONHASHSEED=str(hashseed), OPENBLAS_NUM_THREADS="1")
    r = subprocess.run([python, "-c", _GEN % (os.path.join(REPO, "src"), DEMO_MAP, seed)], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip()


@pytest.fixture(scope="module")
def demo_bench():
    return make_benchmark(DEMO_MAP, 7, per_kind=8)


def test_same_seed_same_bytes_across_processes_and_hash_seeds(demo_bench):
    here = _digest(demo_bench)
    assert here == _digest(make_benchmark(DEMO_MAP, 7, per_kind=8))
    python = VENV if os.path.exists(VENV) else sys.executable
    assert _in_process(python, 7, 0) == here
    assert _in_process(python, 7, 4242) == here
    assert _digest(make_benchmark(DEMO_MAP, 8, per_kind=8)) != here


@pytest.mark.skipif(not (os.path.exists(VENV38) and os.path.exists(VENV)), reason="needs .ws/venv38 and .ws/venv")
def test_python38_and_311_write_the_same_bytes():
    v = subprocess.run([VENV38, "-c", "import sys; print(sys.version_info[:2])"], stdout=subprocess.PIPE,
                       universal_newlines=True).stdout.strip()
    assert v == "(3, 8)"
    assert _in_process(VENV38, 3, 1) == _in_process(VENV, 3, 2)


def test_ground_truth_against_map_and_world(demo_bench, tmp_path):
    from osmag_llm.sim.world import load_world
    out = str(tmp_path / "b")
    write_benchmark(demo_bench, out, DEMO_MAP)
    assert sorted(os.listdir(out)) == ["manifest.json", "map.osm", "queries.json", "world.yaml"]
    qs = load_queries(os.path.join(out, "queries.json"))
    m = load_map(os.path.join(out, "map.osm"))
    check_against_map(qs, m, "queries.json")
    world = load_world(os.path.join(out, "world.yaml"))
    objs = {o.id: o for o in world.objects}
    kinds = set(q.kind for q in qs)
    assert kinds == {"static", "constrained", "relocated", "unmapped", "viewpoint_only"}
    assert any(q.level for q in qs if q.kind == "constrained") and any(not q.level for q in qs
                                                                        if q.kind == "constrained")
    node_labels = [sn.label for sn in m.semantic_nodes.values() if sn.kind == "object"]
    vp_items = [it for sn in m.semantic_nodes.values() if sn.kind == "viewpoint" for it in sn.observed]
    for q in qs:
        assert q.goals, q
        for gid in q.goals:
            o = objs[gid]                     # every goal is a world object ...
            assert o.label == q.object
            assert (o.room, o.level) in q.room_specs, (q, o)     # ... in one of the query's rooms
            assert world.osm_map.area_at((o.x, o.y), o.level).name == o.room
        if q.kind == "relocated":
            assert q.stale == q.goals
            sn = m.semantic_nodes[q.stale[0]]
            moved = objs[q.stale[0]]
            assert moved.source == "moved" and m.areas[sn.room].name != moved.room   # stale node left behind
        if q.kind == "unmapped":
            assert not any(label_matches(q.object, x) for x in node_labels + vp_items)
            assert all(objs[g].source == "added" for g in q.goals)
        if q.kind == "viewpoint_only":
            assert any(label_matches(q.object, x) for x in vp_items)
            assert not any(label_matches(q.object, x) for x in node_labels)
        if q.kind in ("static", "constrained"):
            assert all(objs[g].source == "map" for g in q.goals)
    for o in world.objects:                  # every object inside its room
        assert o.room, o
    removed = [o for o in json.load(open(os.path.join(out, "manifest.json")))["objects"].items()]
    assert dict(removed)["removed"] > 0 and dict(removed)["moved"] > 0
    descs = [a.description for a in m.areas.values() if a.description]
    assert len(descs) >= 10


def test_output_refusals(tmp_path, demo_bench):
    with pytest.raises(BenchmarkError, match="is the input map"):
        write_benchmark(demo_bench, DEMO_MAP, DEMO_MAP)
    full = tmp_path / "full"
    full.mkdir()
    (full / "x").write_text("keep")
    with pytest.raises(BenchmarkError, match="directory is not empty"):
        write_benchmark(demo_bench, str(full), DEMO_MAP)
    assert (full / "x").read_text() == "keep" and os.listdir(str(full)) == ["x"]
    empty = tmp_path / "empty"
    empty.mkdir()
    write_benchmark(demo_bench, str(empty), DEMO_MAP)
    assert len(os.listdir(str(empty))) == 4


def test_cli_errors_are_one_line(tmp_path):
    osmag = [VENV if os.path.exists(VENV) else sys.executable, os.path.join(REPO, "scripts", "osmag")]
    if not os.path.exists(osmag[1]):
        pytest.skip("scripts/osmag missing")

    def run(*args):
        r = subprocess.run(osmag + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, timeout=120)
        return r.returncode, r.stdout, r.stderr
    rc, out, err = run("benchmark", "make", DEMO_MAP, "--seed", "1", "--out", DEMO_MAP)
    assert rc == 1 and err.strip().startswith("osmag benchmark: error: --out") and "input map" in err
    rc, _, err = run("benchmark", "make", DEMO_MAP, "--seed", "1", "--out", str(tmp_path / "o"), "--per-kind", "0")
    assert rc == 1 and "--per-kind must be >= 1" in err and "Traceback" not in err
    rc, _, err = run("benchmark", "make", str(tmp_path / "nope.osm"), "--seed", "1", "--out", str(tmp_path / "o"))
    assert rc == 1 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    rc, _, err = run("benchmark", "make", DEMO_MAP, "--seed", "-1", "--out", str(tmp_path / "o"))
    assert rc == 1 and "the seed must be >= 0" in err and not os.path.exists(str(tmp_path / "o"))
    fifo = str(tmp_path / "fifo.osm")
    os.mkfifo(fifo)                          # read as the loader reads maps: refused, not a hang
    rc, _, err = run("benchmark", "make", fifo, "--seed", "1", "--out", str(tmp_path / "o"))
    assert rc == 1 and "not a regular file" in err and len(err.strip().splitlines()) == 1
    rc, out, _ = run("benchmark", "make", DEMO_MAP, "--seed", "1", "--out", str(tmp_path / "ok"), "--per-kind", "3")
    assert rc == 0 and "rooms" in out and os.path.exists(str(tmp_path / "ok" / "world.yaml"))


def test_map_without_rooms_is_an_error(tmp_path):
    p = tmp_path / "empty.osm"
    p.write_text("<?xml version='1.0'?><osm version='0.6'><node id='1' lat='31.0' lon='121.0'>"
                 "<tag k='name' v='root'/></node></osm>")
    with pytest.raises((BenchmarkError, ValueError)):
        make_benchmark(str(p), 1)


def _imports(path):
    tree = ast.parse(open(path, encoding="utf-8").read())
    out = set()
    for n in ast.walk(tree):
        if isinstance(n, ast.Import):
            out.update(a.name for a in n.names)
        elif isinstance(n, ast.ImportFrom):
            out.add(("." * n.level) + (n.module or ""))
    return out


def test_independence_both_ways():
    bench = glob.glob(os.path.join(REPO, "src", "osmag_llm", "benchmark", "*.py"))
    assert len(bench) >= 8
    for f in bench:
        for imp in _imports(f):
            assert "retrieval" not in imp, (f, imp)
    for f in glob.glob(os.path.join(REPO, "src", "osmag_llm", "retrieval", "**", "*.py"), recursive=True):
        text = open(f, encoding="utf-8").read()
        assert "benchmark" not in text, f      # never imports nor reads the generator's tables
        for imp in _imports(f):
            assert "evaluation" not in imp, (f, imp)
    code = ("import sys; sys.path.insert(0, %r)\nimport osmag_llm.benchmark.generator, osmag_llm.benchmark.cli\n"
            "print(sorted(m for m in sys.modules if m.startswith('osmag_llm.retrieval')))\n"
            % os.path.join(REPO, "src"))
    r = subprocess.run([sys.executable, "-c", code], stdout=subprocess.PIPE, universal_newlines=True, timeout=60)
    assert r.stdout.strip() == "[]"


@pytest.mark.skipif(not os.path.exists(SHARED), reason="../shared/maps absent")
def test_real_building(tmp_path):
    b = make_benchmark(SHARED, 11)
    mf = b.manifest
    assert mf["rooms"]["filled"] >= 60 and mf["levels"] == ["1", "2", "3"]
    assert all(n >= 15 for n in mf["queries"].values()), mf["queries"]
    qs = json.loads(b.files["queries.json"].decode("utf-8"))
    # a room name used on several levels is pinned by {name, level}
    assert all(set(r) == {"name", "level"} for q in qs for r in q["rooms"])
    levels_of = {}
    for q in qs:
        for r in q["rooms"]:
            levels_of.setdefault(r["name"], set()).add(r["level"])
    assert any(len(v) > 1 for v in levels_of.values())


def test_the_relocation_distribution_is_what_move_objects_draws_from():
    """truth.relocation_probabilities (the bound of bench/bench_truth_bounds.py) against 3,000 draws of
    truth.move_objects for one object of the demo map: every room's frequency within 0.03 of its probability."""
    from osmag_llm.benchmark import truth
    from osmag_llm.benchmark.generator import make_world
    from osmag_llm.benchmark.rooms import Locator
    from osmag_llm.benchmark.sampling import Rng
    w = make_world(DEMO_MAP, 11)
    locator = Locator(w.map)
    o = w.moved[0]
    p = truth.relocation_probabilities(o, w.rooms)
    assert abs(sum(p.values()) - 1.0) < 1e-9 and o.room.id not in p
    counts, n = {}, 0
    for seed in range(3000):
        o.moved_to = None
        truth.move_objects(Rng(seed), w.rooms, locator, [o], 1)
        if o.moved_to is not None:          # no free point in the drawn room: not moved (rare)
            counts[o.moved_to[0].id] = counts.get(o.moved_to[0].id, 0) + 1
            n += 1
    assert n > 2900 and set(counts) <= set(p)
    worst = max(abs(counts.get(r, 0) / float(n) - q) for r, q in p.items())
    assert worst < 0.03, worst
    assert max(p.values()) > 2 * min(p.values())          # typed rooms and the level weigh: not uniform
