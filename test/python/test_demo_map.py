"""The bundled demo semantic-osmAG map (maps/demo_building.osm), the fixture every part tests against."""
import json
import os

import pytest

from conftest import DEMO_MAP, REPO
from osmag_llm.map import load_map

QUERIES = os.path.join(REPO, "maps", "demo_building_queries.json")


@pytest.fixture(scope="module")
def demo():
    return load_map(DEMO_MAP)


def test_demo_map_is_clean(demo):
    assert demo.warnings == [], [str(w) for w in demo.warnings]
    assert demo.origin_source == "root"
    assert demo.levels() == ["1", "2"]


def test_demo_map_structure(demo):
    rooms = [a for a in demo.areas.values() if a.area_type == "room"]
    assert len(rooms) >= 10
    connectors = [a for a in demo.areas.values() if a.usage in ("stairs", "elevator")]
    assert {a.usage for a in connectors} == {"stairs", "elevator"}
    g = demo.passage_graph()
    for c in connectors:
        assert c.levels == ["1", "2"]
        # a door to the corridor on each level
        assert {lv for pid, _ in g[c.id] for lv in demo.passages[pid].levels} == {"1", "2"}
    # every room is reachable from every other through passages (stairs/elevator join the levels)
    start = rooms[0].id
    seen, todo = {start}, [start]
    while todo:
        for _, n in g[todo.pop()]:
            if n not in seen:
                seen.add(n)
                todo.append(n)
    assert all(r.id in seen for r in rooms)
    # the hierarchy: rooms -> floor -> building
    for r in rooms:
        chain = [a.name for a in demo.ancestors(r.id)]
        assert chain and chain[-1] == "demo_building", (r.name, chain)


def test_demo_map_semantics(demo):
    objs = [s for s in demo.semantic_nodes.values() if s.kind == "object"]
    views = [s for s in demo.semantic_nodes.values() if s.kind == "viewpoint"]
    assert len(objs) >= 40 and len(views) >= 15
    assert all(s.room is not None and demo.areas[s.room].contains((s.x, s.y)) for s in objs + views)
    assert all(len(v.observed) >= 8 and v.yaw is not None for v in views)
    assert all(a.description for a in demo.areas.values() if a.area_type == "room")
    # some rooms are known only by their description
    assert any(not demo.semantic_in(a.id) for a in demo.areas.values() if a.area_type == "room")
    # stable ids are short even for stacked floors with the same objects at the same x, y
    assert all(len(sid) == 7 for sid in demo.semantic_nodes)


def test_query_ground_truth_names_real_rooms(demo):
    with open(QUERIES) as f:
        queries = json.load(f)
    names = {a.name for a in demo.areas.values()}
    kinds = {}
    for q in queries:
        kinds[q["kind"]] = kinds.get(q["kind"], 0) + 1
        assert q["rooms"] and all(r in names for r in q["rooms"]), q
    assert kinds.get("static", 0) >= 20 and kinds.get("unmapped", 0) >= 10
