#!/usr/bin/env python3
"""Write a synthetic 2-level osmAG map of 150 areas (the size of the authors' map) for bench/bench_render.sh.

Each level: a floor outline (structure), two long corridors joined by a cross corridor, and rows of 5 m x 7 m rooms,
each with a 0.9 m door onto its corridor; stairs and an elevator span both levels; a building outline (structure,
levels 1;2) holds everything.  The whole plan is rotated by 0.7 degrees (as the authors' maps are from ENU), so the
walls are not axis aligned.  Deterministic output.

    /usr/bin/python3 bench/make_bench_map.py OUT.osm [--areas 150]

With ``--rooms N`` and/or ``--levels L`` (or ``--layout building``) it writes a larger building instead (the
benchmark generator's synthetic building, docs/evaluation.md): per level a floor of at least 10 M grid cells at
0.05 m (>= 25 000 m^2 of bounding box), three long corridors spanning the floor joined by cross corridors at both
ends, bands of rooms of varied widths (relative widths 3-20 drawn from a seeded RNG, scaled so that two wings at
the ends fill half of the band: the middle of each corridor passes no room) and depths (6-14 m) on both sides of
each corridor, every room with a door onto its corridor (every 7th door a 3-node passage, as in real maps), stairs
and an elevator spanning all levels.  ``--refs id`` writes osmAG:parent / from / to as way
ids instead of names (default: names).  Deterministic for a ``--seed``.

    /usr/bin/python3 bench/make_bench_map.py OUT.osm --rooms 150 --levels 2 [--seed 0] [--refs id|name]
"""
import argparse
import math
import os
import random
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
        wid = self.new_id()
        self.ways.append("  <way id='%d' visible='true'>\n%s  </way>" % (wid, body))
        return wid

    refs = "name"           # "id": osmAG:parent / from / to hold way ids
    area_ids = None

    def ref(self, name):
        if self.refs == "id":
            return str(self.area_ids[name])
        return name

    def area(self, name, x0, y0, x1, y1, level, area_type="room", parent=None, usage=None, ring=None):
        tags = [("name", name), ("osmAG:type", "area"), ("osmAG:areaType", area_type), ("level", level)]
        if parent:
            tags.append(("osmAG:parent", self.ref(parent)))
        if usage:
            tags.append(("osmAG:area_usage", usage))
        wid = self.way(ring or [(x0, y0), (x1, y0), (x1, y1), (x0, y1)], tags, True)
        if self.area_ids is None:
            self.area_ids = {}
        self.area_ids[name] = wid
        return wid

    def passage(self, name, a, b, frm, to, level, mid=False):
        pts = [a, ((a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0), b] if mid else [a, b]
        self.way(pts, [("name", name), ("osmAG:type", "passage"), ("osmAG:from", self.ref(frm)),
                       ("osmAG:to", self.ref(to)), ("level", level), ("osmAG:passage_type", "handle")], False)

    def text(self):
        return ("<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='make_bench_map.py'>\n" +
                "\n".join(self.node_lines + self.ways) + "\n</osm>\n")


def build(n_areas=150, refs="name"):
    w = Writer()
    w.refs = refs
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

WIDTHS = (3.0, 4.0, 4.0, 5.0, 5.0, 6.0, 8.0, 10.0, 14.0, 20.0)   # relative room widths, scaled to fill a band
CROSS_W, CORR_W, DOOR_W = 3.0, 2.5, 0.9
FILL = 0.5                 # share of a band's length covered by rooms (two wings)
MIN_BBOX_M2 = 25500.0      # >= 10 M cells per level at 0.05 m (the bounding box is what the grid covers)


def build_building(n_rooms=150, n_levels=2, seed=0, refs="name"):
    """The larger synthetic building (module docstring): ``n_rooms`` rooms over ``n_levels`` levels."""
    if n_levels < 1 or n_rooms < n_levels:
        raise ValueError("need --levels >= 1 and --rooms >= --levels")
    rng = random.Random(seed)
    w = Writer()
    w.refs = refs
    levels = [str(i + 1) for i in range(n_levels)]
    depths = [round(6.0 + 8.0 * rng.random(), 1) for _ in range(6)]          # bands: 0 | c0 | 1 2 | c1 | 3 4 | c2 | 5
    ys, y = [], 0.0
    for b in range(6):
        ys.append((y, y + depths[b]))
        y += depths[b]
        if b in (0, 2, 4):
            y += CORR_W
    height = y
    corr_y = [(ys[b][1], ys[b][1] + CORR_W) for b in (0, 2, 4)]
    per_level = [n_rooms // n_levels + (1 if i < n_rooms % n_levels else 0) for i in range(n_levels)]
    per_band = max(1, -(-max(per_level) // 6))
    length = max(MIN_BBOX_M2 / height, per_band * 4.5 + 2 * CROSS_W)
    all_lv = ";".join(levels)
    w.area("building", 0, 0, length, height, all_lv, "structure")
    sx = (CROSS_W, CROSS_W + 5.0)                     # stairs: first slot of band 0; elevator: last slot of band 5
    ex = (length - CROSS_W - 4.0, length - CROSS_W)
    w.area("stairs", sx[0], ys[0][0], sx[1], ys[0][1], all_lv, parent="building", usage="stairs")
    w.area("elevator", ex[0], ys[5][0], ex[1], ys[5][1], all_lv, parent="building", usage="elevator")
    n_pass = 0
    for li, lv in enumerate(levels):
        floor = "floor_%s" % lv
        w.area(floor, 0, 0, length, height, lv, "structure", parent="building")
        corrs = ["corridor_%s_%d" % (lv, k) for k in range(3)]
        for k, (c0, c1) in enumerate(corr_y):
            w.area(corrs[k], CROSS_W, c0, length - CROSS_W, c1, lv, parent=floor)
        for side, x0 in (("west", 0.0), ("east", length - CROSS_W)):
            cross = "corridor_%s_%s" % (lv, side)
            w.area(cross, x0, 0, x0 + CROSS_W, height, lv, parent=floor)
            xw = CROSS_W if side == "west" else length - CROSS_W
            for k, (c0, c1) in enumerate(corr_y):
                w.passage("P%s-%s-%d" % (lv, side, k), (xw, c0 + 0.4), (xw, c1 - 0.4), cross, corrs[k], lv)
                n_pass += 1
        w.passage("P%s-stairs" % lv, (sx[0] + 2.0, ys[0][1]), (sx[0] + 2.0 + DOOR_W, ys[0][1]), "stairs", corrs[0], lv)
        w.passage("P%s-elevator" % lv, (ex[0] + 1.5, ys[5][0]), (ex[0] + 1.5 + DOOR_W, ys[5][0]), "elevator",
                  corrs[2], lv)
        left = per_level[li]
        for b in range(6):
            n = -(-left // (6 - b))
            left -= n
            if n <= 0:
                continue
            x_lo = sx[1] if b == 0 else CROSS_W
            x_hi = ex[0] if b == 5 else length - CROSS_W
            raw = [WIDTHS[int(rng.random() * len(WIDTHS))] for _ in range(n)]
            # two wings (west, east) filling FILL of the band; the corridor between them runs past no room
            west = (n + 1) // 2
            scale = FILL * (x_hi - x_lo) / sum(raw)
            corr = corrs[b // 2]
            door_y = ys[b][1] if b % 2 == 0 else ys[b][0]
            x = x_lo
            for i, rw in enumerate(raw):
                if i == west:
                    x = round(x_hi - scale * sum(raw[west:]), 3)
                x1 = x_hi if i == n - 1 else round(x + rw * scale, 3)
                name = "%s%s%03d" % (lv, "ABCDEF"[b], i)
                w.area(name, x, ys[b][0], x1, ys[b][1], lv, parent=floor)
                dx = x + min(1.0, (x1 - x) / 3.0)
                w.passage("P" + name, (dx, door_y), (dx + DOOR_W, door_y), name, corr, lv, mid=(i % 7 == 3))
                n_pass += 1
                x = x1
    return w


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--areas", type=int, default=150, help="number of areas (default 150; at most 155)")
    ap.add_argument("--rooms", type=int, help="the larger building: this many rooms (besides corridors, stairs, "
                                              "elevator, structures)")
    ap.add_argument("--levels", type=int, help="the larger building: levels (default 2)")
    ap.add_argument("--layout", choices=("classic", "building"), help="classic (the 150-area map, default) or "
                                                                      "building (default when --rooms/--levels)")
    ap.add_argument("--seed", type=int, default=0, help="room widths and band depths of the building (default 0)")
    ap.add_argument("--refs", choices=("name", "id"), default="name",
                    help="osmAG:parent / from / to as area names (default) or way ids")
    args = ap.parse_args()
    layout = args.layout or ("building" if args.rooms is not None or args.levels is not None else "classic")
    if layout == "building":
        rooms, levels = args.rooms if args.rooms is not None else 150, args.levels if args.levels else 2
        if not (1 <= levels <= 200 and levels <= rooms <= 1000000):
            ap.error("--levels must be in [1, 200] and --rooms in [--levels, 1000000]")
        w = build_building(rooms, levels, args.seed, args.refs)
    else:
        if not 11 <= args.areas <= 155:
            ap.error("--areas must be in [11, 155]")
        w = build(args.areas, args.refs)
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.write(w.text())
    os.replace(tmp, args.out)
    n_areas = sum(1 for x in w.ways if "osmAG:type' v='area'" in x)
    n_pass = sum(1 for x in w.ways if "osmAG:type' v='passage'" in x)
    print("%s: %d areas, %d passages, %d nodes" % (args.out, n_areas, n_pass, len(w.node_lines)))


if __name__ == "__main__":
    main()
