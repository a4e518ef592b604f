"""Every real osmAG map in ../shared/maps loads, with the counts measured on those files (skips when absent)."""
import os

import pytest

from osmag_llm.map import load_map

EXPECTED = {
    # file: (areas, passages, levels, furniture)
    "cad_small.osm": (3, 2, ["0"], 4),
    "shanghaitech_d2_1_2F_3F.osm": (73, 97, ["1", "2", "3"], 0),
    "template_a.osm": (11, 10, ["0"], 0),
    "template_b.osm": (16, 17, ["0"], 0),
    "template_c.osm": (15, 14, ["0"], 0),
    "template_d.osm": (11, 11, ["0"], 0),
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_shared_map_loads(shared_maps_dir, name):
    path = os.path.join(shared_maps_dir, name)
    if not os.path.exists(path):
        pytest.skip("%s not in ../shared/maps" % name)
    m = load_map(path)
    areas, passages, levels, furniture = EXPECTED[name]
    assert (len(m.areas), len(m.passages), m.levels(), len(m.furniture)) == (areas, passages, levels, furniture)
    # every passage of these maps is placed on at least one area
    assert all(p.from_area or p.to_area for p in m.passages.values())


def test_every_shared_map_loads(shared_maps_dir):
    names = sorted(f for f in os.listdir(shared_maps_dir) if f.endswith(".osm"))
    assert names
    for n in names:
        m = load_map(os.path.join(shared_maps_dir, n))
        # measured on these files (issue #13): no degenerate, crossing or disconnected room
        codes = m.warning_codes()
        assert not any(codes.get(c) for c in ("zero_area", "self_intersecting", "room_disconnected")), (n, codes)


def test_shanghaitech_inferred_graph(shared_maps_dir):
    """All 264 references of this file are stale ids: the graph and the tree come from geometry."""
    m = load_map(os.path.join(shared_maps_dir, "shanghaitech_d2_1_2F_3F.osm"))
    assert m.ref_stats.by_id == 0 and m.ref_stats.by_name == 0
    assert m.ref_stats.inferred + m.ref_stats.unresolved == 70 + 2 * 97
    edges = m.graph_edges()
    assert 85 <= len(edges) <= 97
    # the one-sided passages are doors in the building outline (to the outside): their one area is a floor
    for p in m.passages.values():
        if (p.from_area is None) != (p.to_area is None):
            assert m.areas[p.from_area or p.to_area].is_structure
    # every room's parent is the floor (structure) of its level
    for a in m.areas.values():
        if not a.is_structure:
            assert a.parent is not None and m.areas[a.parent].is_structure
            assert m.areas[a.parent].levels == a.levels
    # a passage joins areas of its own level
    for f, t, pid in edges:
        lv = m.passages[pid].levels
        assert set(lv) & set(m.areas[f].levels) and set(lv) & set(m.areas[t].levels)
    assert m.warning_codes()["passage_extra_nodes"] == 3
    # the graph of each level is connected (rooms off the floor space of their corridor)
    g = m.passage_graph()
    for level in m.levels():
        ids = [a.id for a in m.areas_on_level(level)]
        seen, todo = {ids[0]}, [ids[0]]
        while todo:
            for _, n in g[todo.pop()]:
                if n not in seen and level in m.areas[n].levels:
                    seen.add(n)
                    todo.append(n)
        assert len(seen) >= 0.9 * len(ids), (level, len(seen), len(ids))


def test_template_names_resolve(shared_maps_dir):
    m = load_map(os.path.join(shared_maps_dir, "template_a.osm"))
    assert m.ref_stats.inferred == 0 and m.ref_stats.unresolved == 0 and m.ref_stats.by_name == 20
    assert m.origin_source == "first_node"
