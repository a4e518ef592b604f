#!/usr/bin/env python3
"""Write the rendering test fixtures of test/data/render/ (deterministic; run after changing this file):

    /usr/bin/python3 test/data/render/make_fixtures.py

two_levels.osm   level 1: rooms `west` [0.02, 4.02] x [0.02, 3.02] and `east` [4.02, 8.02] x [0.02, 3.02] joined by
                 passage D1 on x = 4.02, y 1.02 .. 1.92, a table (furniture) [1.02, 2.02] x [1.02, 2.02] in west, an
                 object node `cup`; level 2: room `hall` [0.02, 8.02] x [0.02, 3.02] and `office`
                 [8.02, 10.02] x [0.02, 3.02] joined by passage D2 on x = 8.02, y 1.02 .. 2.02, a viewpoint node.
                 Every coordinate above is in the osmag frame (the root node is its origin).  Whole-map extent
                 [0.02, 10.02] x [0.02, 3.02]: at 0.05 m with 0.5 m padding the grid is 221 x 81 cells, origin
                 (-0.5, -0.5), x up to 10.55, y up to 3.55, on every level.
broken.osm       not well-formed XML (for the reload-keeps-the-old-map test).
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "src"))
from osmag_llm.map.geo import LocalTangentPlane  # noqa: E402

ROOT = (31.0, 121.0)


def main():
    ltp = LocalTangentPlane(*ROOT)
    nodes, ways = [], []
    ids = {}
    counter = [-1]

    def new_id():
        counter[0] -= 1
        return counter[0]

    def node(x, y, tags=()):
        key = (round(x, 6), round(y, 6))
        if key in ids and not tags:
            return ids[key]
        i = new_id()
        lat, lon = ltp.inverse(x, y)
        body = "".join("    <tag k='%s' v='%s' />\n" % kv for kv in tags)
        if body:
            nodes.append("  <node id='%d' visible='true' lat='%.11f' lon='%.11f'>\n%s  </node>" % (i, lat, lon, body))
        else:
            nodes.append("  <node id='%d' visible='true' lat='%.11f' lon='%.11f' />" % (i, lat, lon))
            ids[key] = i
        return i

    def way(pts, tags, closed):
        refs = [node(x, y) for x, y in pts]
        if closed:
            refs.append(refs[0])
        body = "".join("    <nd ref='%d' />\n" % r for r in refs)
        body += "".join("    <tag k='%s' v='%s' />\n" % kv for kv in tags)
        ways.append("  <way id='%d' visible='true'>\n%s  </way>" % (new_id(), body))

    def box(x0, y0, x1, y1):
        o = 0.02
        return [(x0 + o, y0 + o), (x1 + o, y0 + o), (x1 + o, y1 + o), (x0 + o, y1 + o)]

    nodes.append("  <node id='-1' visible='true' lat='%.11f' lon='%.11f'>\n    <tag k='name' v='root' />\n  </node>"
                 % ROOT)
    area = [("osmAG:type", "area"), ("osmAG:areaType", "room")]
    way(box(0, 0, 4, 3), area + [("name", "west"), ("level", "1")], True)
    way(box(4, 0, 8, 3), area + [("name", "east"), ("level", "1")], True)
    way([(4.02, 1.02), (4.02, 1.92)], [("osmAG:type", "passage"), ("name", "D1"), ("level", "1"),
                                       ("osmAG:from", "west"), ("osmAG:to", "east")], False)
    way(box(1, 1, 2, 2), [("osmAG:furniture_name", "table"), ("osmAG:furniture_type", "table"),
                          ("osmAG:parent", "west")], True)
    way(box(0, 0, 8, 3), area + [("name", "hall"), ("level", "2")], True)
    way(box(8, 0, 10, 3), area + [("name", "office"), ("level", "2")], True)
    way([(8.02, 1.02), (8.02, 2.02)], [("osmAG:type", "passage"), ("name", "D2"), ("level", "2"),
                                       ("osmAG:from", "hall"), ("osmAG:to", "office")], False)
    node(3.02, 0.52, [("semantic_osmAG:object_name", "cup"), ("level", "1"), ("semantic_osmAG:z", "0.8")])
    node(2.02, 2.02, [("semantic_osmAG:observed_object", "sofa, lamp"), ("level", "2"),
                      ("semantic_osmAG:yaw", "0.0")])
    text = ("<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='make_fixtures.py'>\n" +
            "\n".join(nodes + ways) + "\n</osm>\n")
    with open(os.path.join(HERE, "two_levels.osm"), "w") as f:
        f.write(text)
    with open(os.path.join(HERE, "broken.osm"), "w") as f:
        f.write("<?xml version='1.0'?>\n<osm version='0.6'>\n  <node id='1' lat='31.0' lon='121.0'>\n")
    print("wrote two_levels.osm, broken.osm")


if __name__ == "__main__":
    main()
