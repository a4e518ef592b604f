"""maps/demo_building.md: the demo map's description (frame, hierarchy, counts, ASCII floor plans, tables of
rooms, passages, objects and viewpoints, the self-checks, the ground truth format), generated from the map."""
from typing import Dict, List

from .builder import DemoMap
from .geodesy import fmt_num


def ascii_plan(m, lv):
    # type: (DemoMap, str) -> str
    sx, sy = 0.25, 0.5          # metres per column / per row (a character cell is about twice as tall as wide)
    u_min, u_max = 0.0, 30.0
    v_min = -4.0 if lv == "1" else 0.0
    v_max = 16.0
    cols = int(round((u_max - u_min) / sx)) + 1
    rows = int(round((v_max - v_min) / sy)) + 1
    g = [[" "] * cols for _ in range(rows)]

    def cell(u, v):
        return int(round((v_max - v) / sy)), int(round((u - u_min) / sx))

    shown = [a for a in m.areas if a.area_type != "structure" and lv in a.levels]
    for a in shown:
        for i in range(len(a.corners)):
            (u0, v0), (u1, v1) = a.poly[i], a.poly[(i + 1) % len(a.poly)]
            r0, c0 = cell(u0, v0)
            r1, c1 = cell(u1, v1)
            if r0 == r1:
                for c in range(min(c0, c1), max(c0, c1) + 1):
                    if g[r0][c] in (" ", "-"):
                        g[r0][c] = "-"
                    elif g[r0][c] == "|":
                        g[r0][c] = "+"
            else:
                for r in range(min(r0, r1), max(r0, r1) + 1):
                    if g[r][c0] in (" ", "|"):
                        g[r][c0] = "|"
                    elif g[r][c0] == "-":
                        g[r][c0] = "+"
        for (u, v) in a.poly:
            r, c = cell(u, v)
            g[r][c] = "+"
    for p in m.passages:
        if p.level != lv:
            continue
        (ua, va), (ub, vb) = (p.a[0] / 1000.0, p.a[1] / 1000.0), (p.b[0] / 1000.0, p.b[1] / 1000.0)
        ra, ca = cell(ua, va)
        rb, cb = cell(ub, vb)
        if ra == rb:
            for c in range(min(ca, cb), max(ca, cb) + 1):
                g[ra][c] = " "
        else:
            for r in range(min(ra, rb), max(ra, rb) + 1):
                g[r][ca] = " "
    for s in m.semantics:
        if s.level != lv:
            continue
        r, c = cell(s.u, s.v)
        if g[r][c] == " ":
            g[r][c] = "o" if s.kind == "object" else "V"
    for a in shown:
        if not a.code:
            continue
        if a.label:
            lu, lv_ = a.label
        else:
            lu = sum(p[0] for p in a.poly) / len(a.poly)
            lv_ = sum(p[1] for p in a.poly) / len(a.poly)
        r, c = cell(lu, lv_)
        text = a.code
        c0 = max(1, c - len(text) // 2)
        for i, ch in enumerate(text):
            if 0 < c0 + i < cols - 1:
                g[r][c0 + i] = ch
    body = ["".join(row).rstrip() for row in g]
    return "\n".join(body)


DOC_HEAD = """# demo_building.osm: the project's demo semantic-osmAG map

`maps/demo_building.osm` is a synthetic two-storey office building in osmAG (OpenStreetMap XML 0.6, JOSM
style) with this project's `semantic_osmAG:*` tags: object nodes, VLM viewpoints and room descriptions.
It is the one fixture the map model, the LLM prompt builder, the offline retriever, the planners and the
ROS nodes are tested against. `maps/demo_building_queries.json` is retrieval ground truth over it.

**Generated, do not edit by hand.** All three files (`.osm`, `_queries.json`, this `.md`) come from the
declarative layout `tools/demo_map/layout.json`, read by `tools/make_demo_map.py`:

    /usr/bin/python3 tools/make_demo_map.py --all     # rewrite maps/demo_building{.osm,_queries.json,.md}
    /usr/bin/python3 tools/make_demo_map.py --check   # exit 1 when a committed file is stale

The generator is deterministic (byte-identical output), writes atomically and fails with a message if the
layout breaks one of its self-checks (listed at the end).

## Frame and geometry

* Root node `name=root` at lat %(lat)s, lon %(lon)s (ShanghaiTech University). The osmAG metric frame is the
  WGS84 ENU tangent plane at the root (x east, y north, metres), every height 0 (GeographicLib
  `LocalCartesian`, as `osmag_llm.map.geo`). Lat/lon were computed with an exact Newton inverse of that
  forward map; worst round-trip error over all nodes: %(geo).1e m.
* The building is 30 m x 16 m, its south-west outer corner at (%(ox)g, %(oy)g) in the osmAG frame, so the
  building spans x %(ox)g..%(x1)g, y %(oy)g..%(y1)g. The root lies outside the building, 2.8 m south-west of
  that corner. All coordinates below are in the osmAG frame.
* Two levels, `level` "1" and "2" (floor numbers), each %(fh)g m high. `semantic_osmAG:z` is the height
  above the floor of the node's own level (object centroid, or camera height %(cz)g m for viewpoints).
* Walls are axis-aligned. Areas share wall nodes: one node per position, **shared across levels** where
  positions coincide (as in the real ShanghaiTech maps, whose stacked floors reuse nodes). An area ring holds
  its corners, every corner of another area on one of its levels that lies on its walls, and the two nodes of
  each of its own passages. So floor_1 and floor_2 have the same outline but different vertex lists, and the
  two elevator passages (level 1 and level 2) use the same two nodes.
* Area names are unique in the whole map (so ground truth can name rooms without a level); passage names
  `D<level>-<nn>` are unique per level. `osmAG:parent`, `osmAG:from`, `osmAG:to` hold area **names**.

## Hierarchy

    demo_building (structure, level 1;2, outline of the building)
    |- floor_1 (structure, level 1)  -> the level-1 rooms
    |- floor_2 (structure, level 2)  -> the level-2 rooms
    |- stairs  (room, usage stairs,   level 1;2)
    `- elevator (room, usage elevator, level 1;2)
    forecourt (outside, level 1, no parent): in front of the main entrance

## Counts

| what | count |
|---|---|
%(counts)s
"""

DOC_CHECKS = """## Features worth testing against

* non-convex areas: the restrooms and the kitchen are L-shaped, `2F corridor` is T-shaped (a semantic node
  near the inner corner of an L is inside it, its bounding box would mislead);
* rooms spanning both levels (`stairs`, `elevator`, `level=1;2`, parent the building); the stairs' door is at
  the west end of the shared wall on level 1 and at the east end on level 2 (switchback); the elevator's two
  passages (D1-02, D2-02) share both nodes;
* the pantry is reachable only through the kitchen; the kitchen has three doors, the lounge, meeting room,
  robotics lab, seminar room and open office two each; the lobby has a 4 m open passage to the corridor and an
  automatic door to the `forecourt` (areaType outside, no parent);
* rooms without any semantic node, known only by their description: `server room`, `2F storage room`
  (plus the stairs, elevator and forecourt);
* repeated object names across rooms and floors (`sink` in the kitchen and both restrooms, `chair` in seven
  rooms, `monitor` in office 101 on level 1 and four rooms on level 2, `printer` in the copy room and the open
  office) and within one room (two `chair`s in each meeting room, two `bookshelf`s in the library, two
  `desk`/`monitor`/`office chair` in the open office);
* the restrooms are stacked: their sink and toilet nodes have the same x, y on both levels (distinct nodes,
  different `level`);
* a description with an apostrophe (office 101), written as `&apos;` in the XML;
* viewpoint lists use VLM wording that differs from the object node names (`refrigerator` vs `fridge`,
  `television` vs `TV`, `ceiling projector`, plurals).

## What the generator checks before writing

* every ring closed, >= 3 distinct points, no repeated vertex, axis-aligned walls;
* no T-junctions: a corner of another area on a shared level that lies on a wall is a vertex of that wall;
* on each level the rooms (with stairs and elevator) tile the floor outline exactly (area sum, and a 0.25 m
  sample grid where every point inside the floor is in exactly one room); the forecourt is outside the floor;
* parents exist on every level of the child, are structures and contain it; single-level rooms are children
  of their floor, the stairs and elevator of the building;
* each passage is on one level, lies on a wall of both its areas, and its two nodes are consecutive vertices
  of both rings; door widths 0.8-1.7 m (openings wider);
* every room is reachable from the lobby; on each level every room reaches that level's corridor through that
  level's passages; the pantry is reachable only through the kitchen; a room has two doors; stairs and
  elevator have a passage to the corridor on both levels;
* semantic nodes lie strictly inside their room (objects >= 0.1 m from its walls, viewpoints >= 0.5 m), no two
  on the same spot; viewpoint lists have 8-20 distinct items; >= 40 objects, >= 15 viewpoints; one
  single-level non-corridor room has no semantic node; every room has a description;
* lat/lon round trip through the exact ENU forward map < 1 mm;
* ground truth: `static` rooms are exactly the rooms with an object node of that name; `constrained` names
  one room holding the object on the given level (and, for a floor-only constraint, the only one there);
  `viewpoint_only` objects occur in no object name, area name or description, and `rooms` are exactly the
  rooms whose viewpoint lists name them (word match, plural allowed); `unmapped` objects occur nowhere in the
  map's text (substring match over names, descriptions, usages, object names and viewpoint lists).

## Ground truth file

`maps/demo_building_queries.json`: a list of `{"query", "kind", "object", "rooms", "level"?}`; `rooms` are
acceptable room names, best first; `level` (a string) is given on `constrained` queries only: the level of
the one right room (stated in the query, or implied by the room it names).

| kind | meaning | count |
|---|---|---|
%(qcounts)s
"""


def doc_markdown(m):
    # type: (DemoMap) -> str
    n_obj = sum(1 for s in m.semantics if s.kind == "object")
    n_vp = len(m.semantics) - n_obj
    rooms = [a for a in m.areas if a.is_room]
    n_nodes = 1 + len(m.node_order) + len(m.semantics)
    counts = [
        ("areas (ways with osmAG:type=area)", len(m.areas)),
        ("  of which structure (building, 2 floors)", sum(1 for a in m.areas if a.area_type == "structure")),
        ("  of which room (incl. corridors, stairs, elevator)", len(rooms)),
        ("  of which outside", sum(1 for a in m.areas if a.area_type == "outside")),
        ("passages", len(m.passages)),
        ("  on level 1 / level 2", "%d / %d" % (sum(1 for p in m.passages if p.level == "1"),
                                                sum(1 for p in m.passages if p.level == "2"))),
        ("object nodes", n_obj),
        ("viewpoint nodes", n_vp),
        ("nodes in total (root + wall/door nodes + semantic)", n_nodes),
        ("distinct object names", len({s.tags["semantic_osmAG:object_name"] for s in m.semantics
                                       if s.kind == "object"})),
    ]
    lat, lon = m.latlon(0.0, 0.0)
    off = m.layout.building_offset
    head = DOC_HEAD % {
        "lat": lat, "lon": lon, "geo": max(m.geo_worst, 1e-12), "ox": off[0], "oy": off[1],
        "x1": off[0] + 30, "y1": off[1] + 16, "fh": m.layout.floor_height, "cz": m.layout.camera_z,
        "counts": "\n".join("| %s | %s |" % (k.replace("  ", "&nbsp;&nbsp;"), v) for k, v in counts)}
    out = [head]

    def xy(u, v):
        x, y = m.frame_xy(u, v)
        return "(%s, %s)" % (fmt_num(x, 2), fmt_num(y, 2))

    doors_of = {}  # type: Dict[str, List[str]]
    for p in m.passages:
        doors_of.setdefault(p.frm, []).append(p.name)
        doors_of.setdefault(p.to, []).append(p.name)
    for lv in ("1", "2"):
        out.append("## Level %s\n" % lv)
        out.append("Legend: walls `-|+`, doors are gaps, `o` object node, `V` viewpoint (a node hidden under a "
                   "label is not drawn); 1 column = 0.25 m, 1 row = 0.5 m; north is up.\n")
        out.append("```\n" + ascii_plan(m, lv) + "\n```\n")
        out.append("| room | usage | corners (x..x, y..y or polygon) | m2 | doors | objects | viewpoints | "
                   "description |")
        out.append("|---|---|---|---|---|---|---|---|")
        for a in m.areas:
            if a.area_type == "structure" or lv not in a.levels:
                continue
            xs = [p[0] for p in a.poly]
            ys = [p[1] for p in a.poly]
            if len(a.poly) == 4:
                geom = "x %s..%s, y %s..%s" % (fmt_num(min(xs) + off[0], 2),
                                               fmt_num(max(xs) + off[0], 2),
                                               fmt_num(min(ys) + off[1], 2),
                                               fmt_num(max(ys) + off[1], 2))
            else:
                geom = " ".join(xy(*p) for p in a.poly)
            objs = [s.tags["semantic_osmAG:object_name"] for s in m.semantics if s.room == a.name
                    and s.kind == "object"]
            nvp = sum(1 for s in m.semantics if s.room == a.name and s.kind == "viewpoint")
            kind = a.usage or a.area_type
            if len(a.levels) > 1:
                kind += " (levels %s)" % a.level
            out.append("| %s | %s | %s | %s | %s | %s | %d | %s |" % (
                a.name, kind, geom, fmt_num(a.area_m2(), 2), ", ".join(sorted(set(doors_of.get(a.name, []))))
                or "-", ", ".join(objs) or "-", nvp, a.desc or "-"))
        out.append("")
        out.append("Passages on level %s:\n" % lv)
        out.append("| name | from | to | type | width m | nodes (x, y) |")
        out.append("|---|---|---|---|---|---|")
        for p in m.passages:
            if p.level != lv:
                continue
            out.append("| %s | %s | %s | %s | %s | %s %s |" % (
                p.name, p.frm, p.to, p.ptype, fmt_num(p.width(), 2), xy(p.a[0] / 1000.0, p.a[1] / 1000.0),
                xy(p.b[0] / 1000.0, p.b[1] / 1000.0)))
        out.append("")
        out.append("Object nodes on level %s (x, y in the osmAG frame; z above this level's floor):\n" % lv)
        out.append("| room | object | x | y | z |")
        out.append("|---|---|---|---|---|")
        for s in m.semantics:
            if s.level == lv and s.kind == "object":
                x, y = m.frame_xy(s.u, s.v)
                out.append("| %s | %s | %s | %s | %s |" % (s.room, s.tags["semantic_osmAG:object_name"],
                                                           fmt_num(x, 2), fmt_num(y, 2), s.tags["semantic_osmAG:z"]))
        out.append("")
        out.append("Viewpoints on level %s (yaw: rad, CCW from east):\n" % lv)
        out.append("| room | x | y | yaw | observed objects |")
        out.append("|---|---|---|---|---|")
        for s in m.semantics:
            if s.level == lv and s.kind == "viewpoint":
                x, y = m.frame_xy(s.u, s.v)
                out.append("| %s | %s | %s | %s | %s |" % (s.room, fmt_num(x, 2), fmt_num(y, 2),
                                                           s.tags["semantic_osmAG:yaw"],
                                                           s.tags["semantic_osmAG:observed_object"]))
        out.append("")
    qk = {}  # type: Dict[str, int]
    for q in m.layout.queries:
        qk[q[1]] = qk.get(q[1], 0) + 1
    meaning = {"static": "object mapped as object node(s); rooms = the rooms holding it",
               "constrained": "object + room and/or floor; rooms = the one right room",
               "viewpoint_only": "named only in viewpoint lists; rooms = rooms of those viewpoints",
               "unmapped": "named nowhere in the map; rooms chosen by common sense"}
    out.append(DOC_CHECKS % {"qcounts": "\n".join("| %s | %s | %d |" % (k, meaning[k], qk.get(k, 0))
                                                  for k in ("static", "constrained", "viewpoint_only", "unmapped"))})
    return "\n".join(out).rstrip("\n") + "\n"
