"""The response cache trusts nothing it reads back (issue #13).

Before (3ba84ba): a planted entry returned a node that is not in the map, a malformed entry (a JSON list, a node
with a missing field) crashed `osmag retrieve`, and the directory grew without bound."""
import json
import os
import time

import pytest

from conftest import DATA
from osmag_llm.map import load_map
from osmag_llm.retrieval.cache import ResponseCache, cache_key
from osmag_llm.retrieval.mapindex import MapIndex
from osmag_llm.retrieval.result import RetrievalResult, ResponseNode

MAP = os.path.join(DATA, "maps", "semantic.osm")


@pytest.fixture(scope="module")
def ix():
    return MapIndex(load_map(MAP))


def _answer(ix, extra_nodes=()):
    kitchen = next(a for a in ix.rooms if a.name == "kitchen")
    fridge = next(s for s in ix.nodes_in(kitchen) if s.label == "fridge")
    nodes = [ResponseNode(kitchen.sid, "kitchen", "1", fridge.sid, "object", "fridge", 1.0, 1.0, 0.9, 1)]
    nodes += list(extra_nodes)
    return RetrievalResult(query="fridge", nodes=nodes, backend="openai:m"), kitchen, fridge


def _plant(cache, key, obj):
    os.makedirs(cache.dir, exist_ok=True)
    with open(os.path.join(cache.dir, key + ".json"), "w") as f:
        json.dump(obj, f)


def test_planted_nodes_are_dropped_and_positions_come_from_the_map(tmp_path, ix):
    cache = ResponseCache(str(tmp_path))
    ghost = ResponseNode("rffffff", "vault", "1", "offffff", "object", "gold", 99.0, 99.0, 0.0, 2)
    r, kitchen, fridge = _answer(ix, [ghost])
    r.nodes[0].x = r.nodes[0].y = 1234.0                   # a moved position for a real node
    key = cache_key("fridge", "h", "b", "p", "m", 3, 3)
    _plant(cache, key, r.to_dict())
    hit = cache.get(key, ix)
    assert [n.node_id for n in hit.nodes] == [fridge.sid]
    assert (hit.nodes[0].x, hit.nodes[0].y) == (pytest.approx(fridge.x), pytest.approx(fridge.y))
    assert any("not in the map dropped" in w for w in hit.warnings)


def test_entry_with_only_unknown_nodes_is_a_miss_and_removed(tmp_path, ix):
    cache = ResponseCache(str(tmp_path))
    ghost = ResponseNode("rffffff", "vault", "1", "offffff", "object", "gold", 99.0, 99.0, 0.0, 1)
    key = cache_key("gold", "h", "b", "p", "m", 3, 3)
    _plant(cache, key, RetrievalResult(query="gold", nodes=[ghost]).to_dict())
    assert cache.get(key, ix) is None
    assert not os.path.exists(os.path.join(cache.dir, key + ".json"))


@pytest.mark.parametrize("junk", [[1, 2, 3], {"query": "q", "nodes": [{"room_id": "r"}]}, {"nodes": "abc"},
                                  {"query": "q", "nodes": [], "reasoning": 5}, "just a string", None])
def test_malformed_entries_are_misses(tmp_path, ix, junk):
    cache = ResponseCache(str(tmp_path))
    key = cache_key("q", "h", "b", "p", "m", 3, 3)
    _plant(cache, key, junk)
    assert cache.get(key, ix) is None
    assert cache.get(key) is None


def test_truncated_huge_and_old_entries(tmp_path, ix):
    cache = ResponseCache(str(tmp_path), max_age_s=60)
    r, _, _ = _answer(ix)
    os.makedirs(cache.dir)
    for name, text in (("a" * 32, '{"query": "fri'), ("b" * 32, "[" * 100000), ("c" * 32, " " * 400000)):
        with open(os.path.join(cache.dir, name + ".json"), "w") as f:
            f.write(text)
        assert cache.get(name, ix) is None
    key = "d" * 32
    _plant(cache, key, r.to_dict())
    old = time.time() - 3600
    os.utime(os.path.join(cache.dir, key + ".json"), (old, old))
    assert cache.get(key, ix) is None
    assert os.listdir(cache.dir) == []


def test_directory_is_bounded(tmp_path, ix):
    cache = ResponseCache(str(tmp_path), max_files=10, max_bytes=10 ** 9)
    r, _, _ = _answer(ix)
    for i in range(80):
        cache.put("%032x" % i, r)
    cache.prune()
    assert len(os.listdir(cache.dir)) <= 10
    small = ResponseCache(str(tmp_path / "b"), max_files=1000, max_bytes=3000)
    for i in range(40):
        small.put("%032x" % i, r)
    small.prune()
    assert sum(os.path.getsize(os.path.join(small.dir, n)) for n in os.listdir(small.dir)) <= 3000


def test_retriever_survives_a_malformed_entry(tmp_path, monkeypatch):
    """Through Retriever.retrieve: the key file of the query holds a JSON list; the answer is recomputed."""
    from osmag_llm.retrieval import retriever as rmod
    from osmag_llm.retrieval.config import RetrievalConfig
    cfg = RetrievalConfig.from_dict({"cache_dir": str(tmp_path), "backend": "openai", "fallback": False,
                                     "chat": {"base_url": "http://127.0.0.1:9/v1", "timeout_s": 0.5,
                                              "max_retries": 0}})
    ret = rmod.Retriever(load_map(MAP), cfg)
    keys = []
    orig = rmod.cache_key
    monkeypatch.setattr(rmod, "cache_key", lambda *a: keys.append(orig(*a)) or keys[-1])
    assert not ret.retrieve("fridge").cached       # server down: nothing cached, but the key is known
    d = os.path.join(str(tmp_path), "responses")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, keys[0] + ".json"), "w") as f:
        f.write("[1, 2]")
    res = ret.retrieve("fridge")                   # before: TypeError out of from_dict
    assert not res.cached
