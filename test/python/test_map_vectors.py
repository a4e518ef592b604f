"""The hand-made test vectors in test/data/maps: each map's designed facts (the C++ gtests read the same files)."""
import glob
import json
import os

import pytest

from conftest import DATA
from osmag_llm.map import load_map

VECTORS = sorted(glob.glob(os.path.join(DATA, "maps", "*.expected.json")))
MM = 1e-3


def _pair(path):
    with open(path) as f:
        return path.replace(".expected.json", ".osm"), json.load(f)


@pytest.fixture(params=VECTORS, ids=[os.path.basename(v).split(".")[0] for v in VECTORS])
def vector(request):
    osm, exp = _pair(request.param)
    return load_map(osm), exp


def test_there_are_vectors():
    assert len(VECTORS) >= 5


def test_counts_levels_origin(vector):
    m, exp = vector
    c = exp["counts"]
    assert len(m.areas) == c["areas"]
    assert len(m.passages) == c["passages"]
    assert len(m.semantic_nodes) == c["semantic_nodes"]
    assert len(m.furniture) == c["furniture"]
    assert m.levels() == exp["levels"]
    assert m.origin_source == exp["origin_source"]


def test_areas(vector):
    m, exp = vector
    for aid, want in exp["areas"].items():
        a = m.areas[aid]
        assert a.name == want["name"]
        assert a.levels == want["levels"], aid
        assert a.parent == want["parent"], aid
        assert a.parent_how == want["parent_how"], aid
        for key, attr in (("area_type", "area_type"), ("usage", "usage"), ("height", "height"),
                          ("description", "description")):
            if key in want:
                assert getattr(a, attr) == want[key], (aid, key)
        if "polygon" in want:
            assert len(a.polygon) == len(want["polygon"])
            for (x, y), (wx, wy) in zip(a.polygon, want["polygon"]):
                assert abs(x - wx) < MM and abs(y - wy) < MM, (aid, (x, y), (wx, wy))


def test_passages(vector):
    m, exp = vector
    for pid, want in exp["passages"].items():
        p = m.passages[pid]
        got = sorted([(p.from_area, p.from_how), (p.to_area, p.to_how)], key=lambda t: str(t[0]))
        expect = sorted(zip(want["areas"], want["how"]), key=lambda t: str(t[0]))
        assert got == [tuple(e) for e in expect], pid
        assert p.levels == want["levels"], pid
        if "a" in want:
            assert abs(p.a[0] - want["a"][0]) < MM and abs(p.a[1] - want["a"][1]) < MM
            assert abs(p.b[0] - want["b"][0]) < MM and abs(p.b[1] - want["b"][1]) < MM


def test_graph_edges(vector):
    m, exp = vector
    got = sorted(sorted([f, t]) + [pid] for f, t, pid in m.graph_edges())
    assert got == sorted(exp["graph_edges"])
    g = m.passage_graph()
    for f, t, pid in exp["graph_edges"]:
        assert (pid, t) in g[f] and (pid, f) in g[t]


def test_semantic_nodes(vector):
    m, exp = vector
    by_osm = {s.id: s for s in m.semantic_nodes.values()}
    assert sorted(by_osm) == sorted(w["id"] for w in exp["semantic_nodes"])
    for want in exp["semantic_nodes"]:
        s = by_osm[want["id"]]
        assert s.kind == want["kind"] and s.label == want["label"]
        assert abs(s.x - want["x"]) < MM and abs(s.y - want["y"]) < MM
        assert s.level == want["level"] and s.room == want["room"] and s.room_how == want["room_how"]
        for key in ("sid", "observed", "z", "yaw"):
            if key in want:
                assert getattr(s, key) == want[key], (want["id"], key)


def test_reference_stats_and_warnings(vector):
    m, exp = vector
    assert m.ref_stats.as_dict() == exp["ref_stats"]
    assert m.warning_codes() == exp["warning_codes"]
    for w in m.warnings:      # every warning names its element
        assert w.element and w.message


def test_stable_ids_are_short_unique_and_prefixed(vector):
    m, _ = vector
    sids = [a.sid for a in m.areas.values()] + list(m.semantic_nodes)
    assert len(sids) == len(set(sids))
    for a in m.areas.values():
        assert a.sid.startswith("r") and len(a.sid) == 7
    for sid, s in m.semantic_nodes.items():
        if "semantic_osmAG:id" not in s.tags:
            # a '~<osm id>' suffix only when the derived id was taken by an explicit one (sid_clash vector)
            assert sid[0] == ("o" if s.kind == "object" else "v") and len(sid.split("~")[0]) == 7
