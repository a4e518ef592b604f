"""The offline embedded retriever on the demo map (maps/demo_building_queries.json) and on the independent small home
fixture: success rates per query kind, constraints, viewpoint items, priors, the on-disk embedding cache, errors.

Needs onnxruntime + tokenizers and the model directory (tools/setup.d/50-minilm.sh); skips with a message without.
The rates are printed (pytest -s) and recorded as junit properties.
"""
import json
import os

import pytest

from osmag_llm.map import load_map
from osmag_llm.retrieval import RetrievalConfig, Retriever
from osmag_llm.retrieval.embedder import Embedder, ModelDirError, check_model_dir, default_model_dir, runtime_missing
from osmag_llm.retrieval.mapindex import MapIndex
from osmag_llm.retrieval.result import BACKEND_ERROR, BAD_QUERY, SUCCESS

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEMO = os.path.join(REPO, "maps", "demo_building.osm")
DEMO_Q = os.path.join(REPO, "maps", "demo_building_queries.json")
HOME = os.path.join(REPO, "test", "data", "retrieval", "small_home.osm")
HOME_Q = os.path.join(REPO, "test", "data", "retrieval", "small_home_queries.json")


def _model_dir():
    miss = runtime_missing()
    if miss:
        pytest.skip("offline retriever needs the Python package '%s' (tools/python_requirements.txt)" % miss)
    d = default_model_dir()
    try:
        check_model_dir(d)
    except ModelDirError as e:
        pytest.skip("offline model dir absent: %s" % e)
    return d


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    return str(tmp_path_factory.mktemp("retrieval_cache"))


@pytest.fixture(scope="module")
def demo_rt(cache_dir):
    return Retriever(DEMO, RetrievalConfig(model_dir=_model_dir(), cache_dir=cache_dir, response_cache=False))


@pytest.fixture(scope="module")
def home_rt(cache_dir):
    return Retriever(HOME, RetrievalConfig(model_dir=_model_dir(), cache_dir=cache_dir, response_cache=False))


def _rates(rt, qfile):
    queries = json.load(open(qfile, encoding="utf-8"))
    out = {}
    misses = []
    for q in queries:
        res = rt.retrieve(q["query"])
        assert res.outcome == SUCCESS, (q, res.message)
        first = res.room_names()[0]
        ok = first in q["rooms"]
        if q["kind"] == "constrained" and q.get("level"):
            ok = ok and res.nodes[0].level.split(";")[0] == q["level"]
        out.setdefault(q["kind"], []).append(ok)
        if not ok:
            misses.append("%s %r -> %s (want %s)" % (q["kind"], q["query"], res.room_names(), q["rooms"]))
    return {k: (sum(v), len(v)) for k, v in out.items()}, misses


def _report(name, rates, misses, record_property):
    line = "; ".join("%s %d/%d (%.0f%%)" % (k, a, n, 100.0 * a / n) for k, (a, n) in sorted(rates.items()))
    print("\n[retrieval rates] %s: %s" % (name, line))
    for m in misses:
        print("  miss: " + m)
    for k, (a, n) in rates.items():
        record_property("%s_%s" % (name, k), "%d/%d" % (a, n))


def test_demo_query_list_rates(demo_rt, record_property):
    rates, misses = _rates(demo_rt, DEMO_Q)
    _report("demo_building", rates, misses, record_property)
    rate = {k: a / float(n) for k, (a, n) in rates.items()}
    assert rate["static"] >= 0.8, misses            # the bar
    assert rate["constrained"] >= 0.95, misses      # (o, r, f) queries
    assert rate["viewpoint_only"] >= 0.8, misses
    # unmapped objects: a plausible room first far more often than chance (~2 acceptable rooms of 26)
    assert rate["unmapped"] >= 0.6, misses


def test_small_home_rates(home_rt, record_property):
    """A fixture written after tuning, rooms without usage tags: an independent check."""
    rates, misses = _rates(home_rt, HOME_Q)
    _report("small_home", rates, misses, record_property)
    rate = {k: a / float(n) for k, (a, n) in rates.items()}
    assert rate["static"] >= 0.8 and rate["constrained"] >= 0.8 and rate["viewpoint_only"] >= 0.75, misses
    assert rate["unmapped"] >= 0.6, misses


@pytest.mark.parametrize("query,room", [
    ("find the measuring cup", ["kitchen", "pantry"]),
    ("pillow", ["lounge"]),
    ("can opener", ["kitchen", "pantry"]),
    ("soap", ["1F restroom", "2F restroom", "kitchen"]),
    ("dictionary", ["library", "office 204"]),
])
def test_unmapped_plausible_rooms(demo_rt, query, room):
    assert demo_rt.retrieve(query).room_names()[0] in room


def test_answer_shape(demo_rt):
    res = demo_rt.retrieve("coffee machine")
    assert res.backend == "offline" and res.mode == "offline" and not res.fallback_used
    assert res.nodes[0].label == "coffee machine" and res.nodes[0].kind == "object"
    assert [n.rank for n in res.nodes] == list(range(1, len(res.nodes) + 1))
    rooms = res.rooms()
    assert len(rooms) == 3
    # grouped by room: each room's nodes are contiguous
    seq = [n.room_id for n in res.nodes]
    assert seq == sorted(seq, key=rooms.index)
    assert all(seq.count(r) <= 3 for r in rooms)
    assert "coffee machine" in res.reasoning
    res = demo_rt.retrieve("coffee machine", max_rooms=1, max_nodes=2)
    assert len(res.rooms()) == 1 and len(res.nodes) == 2


def test_floor_constraint_is_a_filter(demo_rt):
    res = demo_rt.retrieve("monitor on floor 1")
    assert all(n.level == "1" for n in res.nodes)
    assert res.room_names()[0] == "office 101"
    res = demo_rt.retrieve("monitor on the 2nd floor")
    assert all(n.level == "2" for n in res.nodes)


def test_unknown_floor_is_reported_and_ignored(demo_rt):
    res = demo_rt.retrieve("sofa on floor 7")
    assert res.outcome == SUCCESS and res.room_names()[0] == "lounge"
    assert "level 7 holds no room" in res.message and res.notes == [res.message]


def test_room_constraint_by_type_and_name(demo_rt):
    assert demo_rt.retrieve("chair in the kitchen").room_names()[0] == "kitchen"
    assert demo_rt.retrieve("desk in office 202").room_names()[0] == "office 202"
    assert demo_rt.retrieve("sink in the bathroom on floor 2").room_names()[0] == "2F restroom"   # synonym
    # a room without semantic nodes comes back as the room itself
    res = demo_rt.retrieve("something in the server room")
    assert res.nodes[0].room_name == "server room" and res.nodes[0].kind == "room"


def test_preposition_that_is_not_a_room(demo_rt):
    res = demo_rt.retrieve("I need to heat my lunch in a microwave")
    assert res.room_names()[0] == "kitchen" and res.nodes[0].label == "microwave"


def test_viewpoint_items_scored_separately(demo_rt):
    res = demo_rt.retrieve("screwdriver")
    assert res.room_names()[0] == "robotics lab"
    assert res.nodes[0].kind == "viewpoint" and "screwdriver" in res.nodes[0].label


def test_object_nodes_beat_viewpoint_mentions(demo_rt):
    # "whiteboard" is an object node in both meeting rooms and only a viewpoint item in the seminar room
    assert demo_rt.retrieve("whiteboard").room_names()[0] in ("meeting room", "small meeting room")


def test_room_types_inferred(demo_rt, home_rt):
    off = demo_rt.offline()
    ix = demo_rt.ix
    types = {a.name: off.room_type(a.sid) for a in ix.rooms}
    assert types["kitchen"] == "kitchen" and types["1F restroom"] == "restroom" and types["office 204"] == "office"
    assert types["robotics lab"] == "lab" and types["server room"] == "server room"
    off = home_rt.offline()   # no usage tags: from names / descriptions / contents
    types = {a.name: off.room_type(a.sid) for a in home_rt.ix.rooms}
    assert types["Kitchen"] == "kitchen" and types["Bathroom upstairs"] == "restroom"
    assert types["Living room"] == "lounge" and types["Garage"] == "garage" and types["Bedroom 2"] == "bedroom"


def test_bad_queries(demo_rt):
    for q in ("", "   ", "???", "x" * 600):
        res = demo_rt.retrieve(q)
        assert res.outcome == BAD_QUERY and res.message and not res.nodes


def test_embedding_cache_on_disk(tmp_path):
    md = _model_dir()
    cfg = RetrievalConfig(model_dir=md, cache_dir=str(tmp_path), response_cache=False)
    a = Retriever(DEMO, cfg)
    a.warm_up()
    assert not a.offline().cache_hit
    files = os.listdir(os.path.join(str(tmp_path), "embeddings"))
    assert len(files) == 1 and files[0].startswith(load_map(DEMO).content_hash[:16])
    b = Retriever(DEMO, cfg)
    b.warm_up()
    assert b.offline().cache_hit
    assert b.retrieve("sofa").to_dict()["nodes"] == a.retrieve("sofa").to_dict()["nodes"]
    # another map version -> another cache entry
    text = open(DEMO, encoding="utf-8").read().replace("coffee machine", "espresso machine")
    p = tmp_path / "edited.osm"
    p.write_text(text, encoding="utf-8")
    c = Retriever(str(p), cfg)
    c.warm_up()
    assert not c.offline().cache_hit and len(os.listdir(os.path.join(str(tmp_path), "embeddings"))) == 2
    assert c.retrieve("espresso machine").nodes[0].label == "espresso machine"
    # a corrupt cache file is ignored (and replaced)
    for f in os.listdir(os.path.join(str(tmp_path), "embeddings")):
        open(os.path.join(str(tmp_path), "embeddings", f), "wb").write(b"not a zip")
    d = Retriever(DEMO, cfg)
    d.warm_up()
    assert not d.offline().cache_hit and d.retrieve("sofa").room_names()[0] == "lounge"


def test_bad_model_dir_is_a_clear_backend_error(tmp_path):
    res = Retriever(DEMO, RetrievalConfig(model_dir=str(tmp_path / "nope"), response_cache=False)).retrieve("sofa")
    assert res.outcome == BACKEND_ERROR and "nope" in res.message and "50-minilm" in res.message
    d = tmp_path / "half"
    d.mkdir()
    (d / "model.onnx").write_bytes(b"not onnx")
    res = Retriever(DEMO, RetrievalConfig(model_dir=str(d), response_cache=False)).retrieve("sofa")
    assert res.outcome == BACKEND_ERROR and "tokenizer.json" in res.message
    (d / "tokenizer.json").write_text("{}")
    with pytest.raises(ModelDirError) as ei:
        Embedder(str(d))
    assert str(d) in str(ei.value)


def test_embedder_matches_sentence_transformers_pooling():
    emb = Embedder(_model_dir())
    v = emb.encode(["A man is eating food.", "A man is eating a piece of bread.", "The new movie is awesome."])
    import numpy as np
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-5)
    sims = v @ v.T
    assert sims[0, 1] > 0.6 > sims[0, 2]           # ST reports ~0.75 vs ~0.0 for this pair
    single = emb.encode(["A man is eating food."])[0]
    assert np.allclose(single, v[0], atol=1e-4)      # batching/padding does not change a vector


def test_index_counts():
    ix = MapIndex(load_map(DEMO))
    assert len(ix.rooms) == 26 and len(ix.node_by_sid) == 120
