#!/usr/bin/env python3
"""Writes the hand-designed test vector maps in this folder from layouts given in metres.

Each map's facts (counts, parents, passage edges, positions) are written by hand in <name>.expected.json: they are
what the layout below was designed to mean, not the model's output.  Node ids are negative, as JOSM writes them.
Run: /usr/bin/python3 test/data/maps/make_vectors.py   (needs src/ on the path; writes next to this file)
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "src"))
from osmag_llm.map.geo import LocalTangentPlane  # noqa: E402

LAT0, LON0 = 31.0, 121.0


class Doc:
    def __init__(self, root=True):
        self.ltp = LocalTangentPlane(LAT0, LON0)
        self.nodes = []   # (id, x, y, tags)
        self.ways = []    # (id, refs, tags)
        self.by_xy = {}
        self.next_node = -1001
        self.next_way = -501
        if root:
            self.node(0.0, 0.0, {"name": "root"}, share=False)

    def node(self, x, y, tags=None, share=True, scope=""):
        key = (scope, round(x, 6), round(y, 6))
        if share and not tags and key in self.by_xy:
            return self.by_xy[key]
        nid = str(self.next_node)
        self.next_node -= 1
        self.nodes.append((nid, x, y, tags or {}))
        if share and not tags:
            self.by_xy[key] = nid
        return nid

    def way(self, pts, tags, close=True, wid=None, scope=""):
        """Ways of one ``scope`` (e.g. a level) share nodes at equal coordinates; other scopes get their own."""
        refs = [self.node(x, y, scope=scope) for x, y in pts]
        if close:
            refs.append(refs[0])
        if wid is None:
            wid = str(self.next_way)
            self.next_way -= 1
        self.ways.append((wid, refs, tags))
        return wid

    def write(self, name):
        out = ["<?xml version='1.0' encoding='UTF-8'?>", "<osm version='0.6' generator='JOSM'>"]
        for nid, x, y, tags in self.nodes:
            lat, lon = self.ltp.inverse(x, y)
            head = "  <node id='%s' action='modify' visible='true' lat='%.11f' lon='%.11f'" % (nid, lat, lon)
            if tags:
                out.append(head + ">")
                out += ["    <tag k='%s' v='%s' />" % (k, v) for k, v in tags.items()]
                out.append("  </node>")
            else:
                out.append(head + " />")
        for wid, refs, tags in self.ways:
            out.append("  <way id='%s' action='modify' visible='true'>" % wid)
            out += ["    <nd ref='%s' />" % r for r in refs]
            out += ["    <tag k='%s' v='%s' />" % (k, v) for k, v in tags.items()]
            out.append("  </way>")
        out.append("</osm>")
        with open(os.path.join(HERE, name), "w") as f:
            f.write("\n".join(out) + "\n")


def area(name, level=None, parent=None, area_type="room", **extra):
    t = {"osmAG:type": "area", "osmAG:areaType": area_type, "name": name}
    if level is not None:
        t["level"] = level
    if parent is not None:
        t["osmAG:parent"] = parent
    t.update(extra)
    return t


def passage(name, frm, to, level=None):
    t = {"osmAG:type": "passage", "name": name, "osmAG:from": frm, "osmAG:to": to}
    if level is not None:
        t["level"] = level
    return t


def two_rooms():
    """Floor 10x4 m split into room_a (x 0..5) and room_b (x 5..10); a 1 m door at x=5, y 1..2."""
    d = Doc()
    d.way([(0, 0), (5, 0), (10, 0), (10, 4), (5, 4), (0, 4)], area("floor", "1", area_type="structure"), wid="-100")
    d.way([(0, 0), (5, 0), (5, 1), (5, 2), (5, 4), (0, 4)], area("room_a", "1", "floor", height="3"), wid="-101")
    d.way([(5, 0), (10, 0), (10, 4), (5, 4), (5, 2), (5, 1)], area("room_b", None, "-100"), wid="-102")
    d.way([(5, 1), (5, 2)], passage("door_ab", "room_a", "room_b", "1"), close=False, wid="-103")
    d.write("two_rooms.osm")


def stale_refs():
    """Rooms off an unmapped corridor: the floor (20x8) holds office_1 (0..6 x 0..3) and office_2 (14..20 x 0..3);
    the corridor y 3..5 is floor space.  Every reference is a stale id; door_1 lies on office_1's top wall, door_2
    on office_2's top wall; lab (0..6 x 5..8) shares a wall door with nothing: door_3 on its bottom wall."""
    d = Doc()
    d.way([(0, 0), (20, 0), (20, 8), (0, 8)], area("F1", "1", area_type="structure"), wid="-200")
    d.way([(0, 0), (6, 0), (6, 3), (3, 3), (2, 3), (0, 3)], area("office_1", "1", "-999"), wid="-201")
    d.way([(14, 0), (20, 0), (20, 3), (17, 3), (16, 3), (14, 3)], area("office_2", "1", "-999"), wid="-202")
    d.way([(0, 5), (2, 5), (3, 5), (6, 5), (6, 8), (0, 8)], area("lab", "1", "-999"), wid="-203")
    d.way([(2, 3), (3, 3)], passage("door_1", "-998", "-997", "1"), close=False, wid="-204")
    d.way([(16, 3), (17, 3)], passage("door_2", "-998", "-997", "1"), close=False, wid="-205")
    d.way([(2, 5), (3, 5)], passage("door_3", "lab", "-997", "1"), close=False, wid="-206")
    d.write("stale_refs.osm")


def multilevel():
    """Two levels of the same 10x10 floor plan.  Each level has its own nodes.  The offices share the name 'office'
    (resolved same level first); the stairs span both levels ('1;2') and their doors carry no level (inherited
    from the hall and the stairs they join).  Two small rooms test level ordering (-1, 0.5)."""
    d = Doc()
    d.way([(0, 0), (10, 0), (10, 10), (0, 10)], area("building", "1;2", area_type="structure"), wid="-300",
          scope="b")
    for lv in ("1", "2"):
        base = -310 if lv == "1" else -320
        d.way([(0, 0), (10, 0), (10, 10), (0, 10)], area("floor_" + lv, lv, "building", area_type="structure"),
              wid=str(base), scope=lv)
        d.way([(0, 0), (6, 0), (6, 4), (6, 5), (6, 6), (6, 7), (6, 10), (0, 10)], area("hall_" + lv, lv,
                                                                                       "floor_" + lv),
              wid=str(base - 1), scope=lv)
        d.way([(6, 0), (10, 0), (10, 5), (6, 5), (6, 4)], area("office", lv, "floor_" + lv), wid=str(base - 2),
              scope=lv)
        d.way([(6, 4), (6, 5)], passage("office_door_" + lv, "hall_" + lv, "office", lv), close=False,
              wid=str(base - 3), scope=lv)
        d.way([(6, 6), (6, 7)], passage("stairs_door_" + lv, "hall_" + lv, "stairs"), close=False,
              wid=str(base - 4), scope=lv)
    d.way([(6, 5), (10, 5), (10, 10), (6, 10), (6, 7), (6, 6)], area("stairs", "1;2", "building",
                                                                     **{"osmAG:area_usage": "stairs"}), wid="-330",
          scope="s")
    d.way([(3, 3), (3, 4), (4, 4)], area("basement_room", "-1"), wid="-340", scope="-1")
    d.way([(3, 6), (3, 7), (4, 7)], area("mezzanine", "0.5"), wid="-341", scope="0.5")
    d.write("multilevel.osm")


def semantic():
    """One 8x6 room 'kitchen' and a 4x6 room 'pantry' (x 8..12) with semantic nodes."""
    d = Doc()
    d.way([(0, 0), (8, 0), (8, 2), (8, 3), (8, 6), (0, 6)],
          area("kitchen", "1", **{"semantic_osmAG:description": "A kitchen with a fridge and a sink."}), wid="-400")
    d.way([(8, 0), (12, 0), (12, 6), (8, 6), (8, 3), (8, 2)], area("pantry", "1"), wid="-401")
    d.way([(8, 2), (8, 3)], passage("pantry_door", "kitchen", "pantry", "1"), close=False, wid="-402")
    d.node(1.0, 1.0, {"semantic_osmAG:object_name": "fridge", "level": "1", "osmAG:parent": "kitchen",
                      "semantic_osmAG:z": "0.9"}, share=False)
    d.node(7.0, 5.0, {"semantic_osmAG:object_name": "sink", "level": "1"}, share=False)
    d.node(10.0, 4.0, {"semantic_osmAG:object_name": "shelf", "semantic_osmAG:id": "o_shelf"}, share=False)
    d.node(4.0, 3.0, {"semantic_osmAG:observed_object": "fridge, sink, mug, kettle, measuring cup",
                      "semantic_osmAG:yaw": "1.5708", "level": "1", "osmAG:parent": "kitchen"}, share=False)
    d.node(20.0, 20.0, {"semantic_osmAG:object_name": "lost box", "level": "1"}, share=False)
    d.write("semantic.osm")


def untidy():
    """No root; an unclosed ring; a 3-node passage; an unreferenced node; duplicate names; a missing parent name."""
    d = Doc(root=False)
    d.way([(0, 0), (4, 0), (4, 1), (4, 2), (4, 4), (0, 4)], area("room", "0"), close=False, wid="-600")
    d.way([(4, 0), (8, 0), (8, 4), (4, 4), (4, 2), (4, 1)], area("room", "0", "ghost_parent"), wid="-601")
    refs = [d.node(4, 1), d.node(4, 1.5), d.node(4, 2)]
    d.ways.append(("-602", refs, passage("door", "-600", "-601", "0")))
    d.node(30.0, 30.0)
    d.write("untidy.osm")


def sid_clash():
    """An explicit semantic_osmAG:id equal to another node's derived id: both nodes are kept (the second under
    '<derived>~<osm id>'), with a duplicate_stable_id warning.  o0b6290 is the derived id of the lamp below."""
    d = Doc()
    d.way([(0, 0), (6, 0), (6, 4), (0, 4)], area("den", "1"), wid="-700")
    d.node(1.0, 1.0, {"semantic_osmAG:object_name": "vase", "level": "1", "semantic_osmAG:id": "o0b6290"}, share=False)
    d.node(3.0, 2.0, {"semantic_osmAG:object_name": "lamp", "level": "1"}, share=False)
    d.write("sid_clash.osm")


def empty_labels():
    """An object whose name is blank and a viewpoint whose list is empty: kept (their ids are derived as for any
    node), each with a bad_value warning (the node names nothing)."""
    d = Doc()
    d.way([(0, 0), (6, 0), (6, 4), (0, 4)], area("den", "1"), wid="-900")
    d.node(1.0, 1.0, {"semantic_osmAG:object_name": "  ", "level": "1"}, share=False)
    d.node(3.0, 2.0, {"semantic_osmAG:observed_object": "", "level": "1"}, share=False)
    d.node(5.0, 3.0, {"semantic_osmAG:object_name": "lamp", "level": "1"}, share=False)
    d.write("empty_labels.osm")


def level_spelling():
    """Rooms on level "1"; an object tagged level "1.0" without a parent and a door tagged "1.0" naming no rooms:
    the object lies in its room by containment and the door joins both rooms by its sides, as if tagged "1"."""
    d = Doc()
    d.way([(0, 0), (4, 0), (4, 1), (4, 2), (4, 4), (0, 4)], area("west", "1"), wid="-910")
    d.way([(4, 0), (8, 0), (8, 4), (4, 4), (4, 2), (4, 1)], area("east", "1"), wid="-911")
    d.way([(4, 1), (4, 2)], {"osmAG:type": "passage", "name": "door", "level": "1.0"}, close=False, wid="-912",
          scope="door")         # its own nodes: only the probes either side can find its rooms
    d.node(6.0, 3.0, {"semantic_osmAG:object_name": "chair", "level": "1.0"}, share=False)
    d.write("level_spelling.osm")


def geometry_warnings():
    """Floor F (20x10, structure) with room_a | room_b joined by a door; a bow-tie room (its ring crosses itself)
    and a sliver (three collinear points: zero area), each with a door to room_b; an island room with no passage."""
    d = Doc()
    d.way([(0, 0), (20, 0), (20, 10), (0, 10)], area("F", "1", area_type="structure"), wid="-800")
    d.way([(0, 0), (4, 0), (4, 1), (4, 2), (4, 4), (0, 4)], area("room_a", "1", "F"), wid="-801")
    d.way([(4, 0), (8, 0), (8, 4), (4, 4), (4, 2), (4, 1)], area("room_b", "1", "F"), wid="-802")
    d.way([(10, 0), (14, 3), (14, 0), (10, 2)], area("bowtie", "1", "F"), wid="-803")
    d.way([(16, 0), (18, 0), (20, 0)], area("sliver", "1", "F"), wid="-804")
    d.way([(12, 6), (16, 6), (16, 9), (12, 9)], area("island", "1", "F"), wid="-805")
    d.way([(4, 1), (4, 2)], passage("door_ab", "room_a", "room_b", "1"), close=False, wid="-806")
    d.way([(8, 1), (8, 2)], passage("door_b_bowtie", "room_b", "bowtie", "1"), close=False, wid="-807")
    d.way([(8, 2.5), (8, 3)], passage("door_b_sliver", "room_b", "sliver", "1"), close=False, wid="-808")
    d.write("geometry_warnings.osm")


if __name__ == "__main__":
    two_rooms()
    stale_refs()
    multilevel()
    semantic()
    untidy()
    sid_clash()
    geometry_warnings()
    empty_labels()
    level_spelling()
    print("wrote test vector maps to", HERE)
