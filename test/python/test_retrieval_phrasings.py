"""The frozen phrasings of issue #12 (test/data/retrieval/phrasings.json, committed before the parser changes and
never edited): purpose phrasings, floors and room phrases, each with its expected parse; and their resolution on
maps (floors -> levels that hold rooms, notes, first rooms).  Results are printed once (pytest -s)."""
import json
import os

import pytest

from osmag_llm.map import load_map
from osmag_llm.retrieval.floors import resolve_floor, room_levels
from osmag_llm.retrieval.mapindex import MapIndex
from osmag_llm.retrieval.query import parse_query

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PHRASINGS = json.load(open(os.path.join(REPO, "test", "data", "retrieval", "phrasings.json"), encoding="utf-8"))
_MAPS = {}


def _ix(path):
    p = os.path.join(REPO, path)
    if not os.path.exists(p):
        pytest.skip("%s is absent" % path)
    if p not in _MAPS:
        _MAPS[p] = MapIndex(load_map(p))
    return _MAPS[p]


def test_every_parse_phrasing():
    misses = []
    for e in PHRASINGS["parse"]:
        p = parse_query(e["query"])
        got = {"object": p.object, "floor": p.level_text, "rooms": [c[1] for c in p.candidates], "types": p.types}
        want = {k: e[k] for k in ("object", "floor", "rooms", "types")}
        if got != want:
            misses.append("%r: got %s, want %s" % (e["query"], got, want))
    n = len(PHRASINGS["parse"])
    print("\n[phrasings] parse: %d/%d as expected" % (n - len(misses), n))
    assert not misses, "\n".join(misses)


@pytest.mark.parametrize("e", [e for e in PHRASINGS["on_map"] if parse_query(e["query"]).level_text is not None],
                         ids=lambda e: "%s@%s" % (e["query"], e["robot_level"] or "-"))
def test_floor_resolution(e):
    ix = _ix(e["map"])
    p = parse_query(e["query"])
    level, note = resolve_floor(room_levels(ix), p.level_text, p.level_kind, e["robot_level"])
    assert level == e["level"], note
    if e["note"] is None:
        assert note == ""
    else:
        assert e["note"] in note


def _model_rt():
    from osmag_llm.retrieval import RetrievalConfig, Retriever
    from osmag_llm.retrieval.embedder import ModelDirError, check_model_dir, default_model_dir, runtime_missing
    if runtime_missing():
        pytest.skip("offline retriever runtime missing")
    try:
        check_model_dir(default_model_dir())
    except ModelDirError as e:
        pytest.skip("offline model dir absent: %s" % e)
    return lambda path: Retriever(load_map(os.path.join(REPO, path)),
                                  RetrievalConfig(cache_dir="none", response_cache=False))


def test_on_map_with_the_offline_retriever():
    make = _model_rt()
    rts = {}
    ok = 0
    misses = []
    entries = [e for e in PHRASINGS["on_map"] if os.path.exists(os.path.join(REPO, e["map"]))]
    for e in entries:
        rt = rts.get(e["map"]) or rts.setdefault(e["map"], make(e["map"]))
        res = rt.retrieve(e["query"], robot_level=e["robot_level"])
        bad = []
        if e["level"] is not None and res.nodes and res.nodes[0].level.split(";")[0] != e["level"]:
            bad.append("first node on level %s" % res.nodes[0].level)
        if e["note"] is not None and not any(e["note"] in n for n in res.notes):
            bad.append("no note with %r in %s" % (e["note"], res.notes))
        if e["first_room"] is not None and res.room_names()[0] not in e["first_room"]:
            bad.append("first room %s" % res.room_names()[0])
        if e["note"] is None and e["first_room"] is not None and res.notes:
            bad.append("unexpected notes %s" % res.notes)
        if bad:
            misses.append("%r (robot level %r): %s" % (e["query"], e["robot_level"], "; ".join(bad)))
        else:
            ok += 1
    print("\n[phrasings] on maps: %d/%d as expected" % (ok, len(entries)))
    assert not misses, "\n".join(misses)
