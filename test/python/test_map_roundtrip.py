"""Writing round-trips: load -> save keeps every element, attribute and unknown tag; edits are JOSM-style."""
import os
import re

import pytest
from lxml import etree

from conftest import DATA
from osmag_llm.map import load_map
from osmag_llm.map import semantic_keys as K
from osmag_llm.map.editor import add_semantic_node, remove_semantic_nodes, save_map, set_area_tags


def _signature(path):
    root = etree.parse(path).getroot()
    return [(el.tag, sorted(el.attrib.items()), [(c.tag, sorted(c.attrib.items())) for c in el]) for el in root]


@pytest.mark.parametrize("name", ["two_rooms.osm", "semantic.osm", "untidy.osm"])
def test_load_save_keeps_everything(tmp_path, name):
    src = os.path.join(DATA, "maps", name)
    m = load_map(src)
    out = str(tmp_path / name)
    save_map(m, out)
    assert _signature(src) == _signature(out)


def test_unknown_tags_survive_on_real_map(tmp_path, shared_maps_dir):
    src = os.path.join(shared_maps_dir, "shanghaitech_d2_1_2F_3F.osm")
    m = load_map(src)
    out = str(tmp_path / "st.osm")
    save_map(m, out)
    assert _signature(src) == _signature(out)
    text = open(out).read()
    assert "osmAG:WiFi:BSSID:2.4G:0" in text and "action=\"modify\"" in text


def test_add_nodes_and_description_then_reload(tmp_path):
    src = os.path.join(DATA, "maps", "two_rooms.osm")
    m = load_map(src)
    nid = add_semantic_node(m, "object", "kettle", 2.5, 3.25, "1", "room_a", {K.Z: "0.95"})
    vid = add_semantic_node(m, "viewpoint", "kettle, mug, sink", 7.0, 2.0, "1", extra={K.YAW: "3.14"})
    set_area_tags(m, "-102", {K.DESCRIPTION: "A quiet room with a sofa."})
    out = str(tmp_path / "edited.osm")
    save_map(m, out)
    m2 = load_map(out)
    assert int(nid) < -1000 and int(vid) < int(nid)          # new negative ids below every existing one
    by_id = {s.id: s for s in m2.semantic_nodes.values()}
    k, v = by_id[nid], by_id[vid]
    assert (k.kind, k.label, k.room, k.room_how, k.z) == ("object", "kettle", "-101", "name", 0.95)
    assert abs(k.x - 2.5) < 1e-4 and abs(k.y - 3.25) < 1e-4
    assert (v.kind, v.observed, v.room, v.room_how) == ("viewpoint", ["kettle", "mug", "sink"], "-102", "contained")
    assert m2.areas["-102"].description == "A quiet room with a sofa."
    assert m2.warnings == []
    # the original file is untouched
    assert "kettle" not in open(src).read()
    assert remove_semantic_nodes(m2, [nid]) == 1


def test_save_is_atomic(tmp_path, monkeypatch):
    src = os.path.join(DATA, "maps", "two_rooms.osm")
    target = tmp_path / "keep.osm"
    target.write_bytes(open(src, "rb").read())
    m = load_map(str(target))
    add_semantic_node(m, "object", "lamp", 1.0, 1.0, "1")
    import osmag_llm.map.xml_io as xio

    def boom(*a, **k):
        raise OSError("disk full")
    monkeypatch.setattr(xio.os, "replace", boom)
    with pytest.raises(OSError):
        save_map(m)
    assert target.read_bytes() == open(src, "rb").read()            # the user's file is intact
    assert [p.name for p in tmp_path.iterdir()] == ["keep.osm"]    # no temp file left behind


def test_stable_ids_survive_josm_renumbering(tmp_path):
    """JOSM upload renumbers every element (negative -> positive ids): stable ids stay the same."""
    src = os.path.join(DATA, "maps", "semantic.osm")
    text = open(src).read()
    ids = sorted(set(re.findall(r"(?:id|ref)='(-\d+)'", text)), key=lambda s: int(s))
    mapping = {old: str(100000 + n) for n, old in enumerate(ids)}
    new = re.sub(r"(id|ref)='(-\d+)'", lambda mo: "%s='%s'" % (mo.group(1), mapping[mo.group(2)]), text)
    new = new.replace(" action='modify'", "")
    p = tmp_path / "uploaded.osm"
    p.write_text(new)
    a, b = load_map(src), load_map(str(p))
    assert sorted(a.semantic_nodes) == sorted(b.semantic_nodes)
    assert sorted(x.sid for x in a.areas.values()) == sorted(x.sid for x in b.areas.values())
    for sid, s in a.semantic_nodes.items():
        t = b.semantic_nodes[sid]
        assert (s.label, a.areas[s.room].name if s.room else None) == \
               (t.label, b.areas[t.room].name if t.room else None)
