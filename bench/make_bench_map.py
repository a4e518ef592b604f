#!/usr/bin/env python3
"""Write a synthetic 2-level osmAG map of 150 areas (the size of the authors' map) for bench/bench_render.sh.

Each level: a floor outline (structure), two long corridors joined by a cross corridor, and rows of 5 m x 7 m rooms,
each with a 0.9 m door onto its corridor; stairs and an elevator span both levels; a building outline (structure,
levels 1;2) holds everything.  The whole plan is rotated by 0.7 degrees (as the authors' maps are from ENU), so the
walls are not axis aligned.  Deterministic output.

    /usr/bin/python3 bench/make_bench_map.py OUT.osm [--areas 150]
"""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "src"))
from osmag_llm.map.geo import LocalTangentPlane  # noqa: E402

ROOT = (31.1795, 121.591)
YAW = math.radians(0.7)
ORIGIN = (5.0, 5.0)
ROOM_W, ROOM_D, CORR = 5.0, 7.0, 2.5
COLS = 19


def rot(x, y):
    c, s = math.cos(YAW), math.sin(YAW)
    return (ORIGIN[0] + c * x - s * y, ORIGIN[1] + s * x + c * y)


class Writer:
    def __init__(self):
        self.ltp = LocalTangentPlane(*ROOT)
        self.nodes = {}     # rounded (x, y) -> id
        self.node_lines = []
        self.ways = []
        self.next_id = -1
        root = self.new_id()
        self.node_lines.append("  <node id='%d' visible='true' lat='%.10f' lon='%.10f'>\n"
                               "    <tag k='name' v='root' />\n  </node>" % (root, ROOT[0], ROOT[1]))

    def new_id(self):
        i = self.next_id
        self.next_id -= 1
        return i

    def node(self, x, y):
        key = (round(x, 4), round(y, 4))
        if key not in self.nodes:
            i = self.new_id()
            px, py = rot(x, y)
            lat, lon = self.ltp.inverse(px, py)
            self.nodes[key] = i
            self.node_lines.append("  <node id='%d' visible='true' lat='%.10f' lon='%.10f' />" % (i, lat, lon))
        return self.nodes[key]

    def way(self, pts, tags, closed):
        refs = [self.node(x, y) for x, y in pts]
        if closed:
            refs.append(refs[0])
        body = "".join("    <nd ref='%d' />\n" % r for r in refs)
        body += "".join("    <tag k='%s' v='%s' />\n" % (k, v) for k, v in tags)
        self.ways.append("  <way id='%d' visible='true'>\n%s  </way>" % (self.new_id(), body))

    def area(self, name, x0, y0, x1, y1, level, area_type="room", parent=None, usage=None):
        tags = [("name", name), ("osmAG:type", "area"), ("osmAG:areaType", area_type), ("level", level)]
        if parent:
            tags.append(("osmAG:parent", parent))
        if usage:
            tags.append(("osmAG:area_usage", usage))
        self.way([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], tags, True)

    def passage(self, name, a, b, frm, to, level):
        self.way([a, b], [("name", name), ("osmAG:type", "passage"), ("osmAG:from", frm), ("osmAG:to", to),
                          ("level", level), ("osmAG:passage_type", "handle")], False)

    def text(self):
        return ("<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='make_bench_map.py'>\n" +
                "\n".join(self.node_lines + self.ways) + "\n</osm>\n")


def build(n_areas=150):
    w = Writer()
    length = COLS * ROOM_W
    # rows (y ranges): A | corridor 1 | B | C | corridor 2 | D
    ya = (0.0, ROOM_D)
    yc1 = (ya[1], ya[1] + CORR)
    yb = (yc1[1], yc1[1] + ROOM_D)
    yc = (yb[1], yb[1] + ROOM_D)
    yc2 = (yc[1], yc[1] + CORR)
    yd = (yc2[1], yc2[1] + ROOM_D)
    height = yd[1]
    w.area("building", 0, 0, length, height, "1;2", "structure")
    w.area("stairs", 0, yd[0], ROOM_W, yd[1], "1;2", parent="building", usage="stairs")
    w.area("elevator", length - ROOM_W, ya[0], length, ya[1], "1;2", parent="building", usage="elevator")
    rooms = []
    for lv in ("1", "2"):
        floor = "floor_%s" % lv
        c1, c2, cx = "corridor_%s_south" % lv, "corridor_%s_north" % lv, "corridor_%s_cross" % lv
        w.area(floor, 0, 0, length, height, lv, "structure", parent="building")
        w.area(c1, 0, yc1[0], length, yc1[1], lv, parent=floor)
        w.area(c2, 0, yc2[0], length, yc2[1], lv, parent=floor)
        w.area(cx, 0, yb[0], ROOM_W, yc[1], lv, parent=floor)
        w.passage("P%s-cross-s" % lv, (1.0, yb[0]), (4.0, yb[0]), cx, c1, lv)
        w.passage("P%s-cross-n" % lv, (1.0, yc[1]), (4.0, yc[1]), cx, c2, lv)
        w.passage("P%s-stairs" % lv, (1.5, yd[0]), (2.4, yd[0]), "stairs", c2, lv)
        w.passage("P%s-elevator" % lv, (length - 3.0, ya[1]), (length - 2.1, ya[1]), "elevator", c1, lv)
        for row, (y0, y1), door_y, corr in (("A", ya, ya[1], c1), ("B", yb, yb[0], c1),
                                            ("C", yc, yc[1], c2), ("D", yd, yd[0], c2)):
            for col in range(COLS):
                if (row in "BC" and col == 0) or (row == "D" and col == 0) or (row == "A" and col == COLS - 1):
                    continue
                rooms.append((lv, row, col, y0, y1, door_y, corr, floor))
    # 11 areas besides the rooms; drop rooms from the end (level 2, row D) down to n_areas
    rooms = rooms[:max(0, n_areas - 11)]
    for lv, row, col, y0, y1, door_y, corr, floor in rooms:
        x0 = col * ROOM_W
        name = "%s%s%02d" % (lv, row, col)
        w.area(name, x0, y0, x0 + ROOM_W, y1, lv, parent=floor)
        w.passage("P" + name, (x0 + 2.0, door_y), (x0 + 2.9, door_y), name, corr, lv)
    return w


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--areas", type=int, default=150, help="number of areas (default 150; at most 155)")
    args = ap.parse_args()
    w = build(args.areas)
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.write(w.text())
    os.replace(tmp, args.out)
    n_areas = sum(1 for x in w.ways if "osmAG:type' v='area'" in x)
    n_pass = sum(1 for x in w.ways if "osmAG:type' v='passage'" in x)
    print("%s: %d areas, %d passages, %d nodes" % (args.out, n_areas, n_pass, len(w.node_lines)))


if __name__ == "__main__":
    main()
