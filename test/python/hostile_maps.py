"""Generators of hostile-but-valid osmAG maps shared by the hardening tests and bench/probe_hostile.py."""
import math

LAT0, LON0 = 31.0, 121.0
_DLAT = 1.0 / 110900.0                                   # degrees per metre, near enough at 31 N
_DLON = 1.0 / (111300.0 * math.cos(math.radians(LAT0)))


def nested_map(depth: int, deepest_first: bool = True) -> str:
    """``depth`` concentric square areas, each the osmAG:parent (by way id) of the next; only the outermost has a
    level.  The tree is a chain ``depth`` deep; ``deepest_first`` writes the innermost way first (so no walk can
    lean on its parent having been handled before it)."""
    lines = ["<?xml version='1.0' encoding='UTF-8'?>", "<osm version='0.6'>",
             "  <node id='1' lat='%.10f' lon='%.10f'><tag k='name' v='root'/></node>" % (LAT0, LON0)]
    ways = []
    nid = 2
    for i in range(depth):
        h = (depth - i) * 0.001 + 1.0
        ids = []
        for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            lines.append("  <node id='%d' lat='%.11f' lon='%.11f'/>" % (nid, LAT0 + sy * h * _DLAT,
                                                                       LON0 + sx * h * _DLON))
            ids.append(nid)
            nid += 1
        w = ["  <way id='%d'>" % (1000000 + i)] + ["    <nd ref='%d'/>" % r for r in ids + ids[:1]]
        w.append("    <tag k='osmAG:type' v='area'/><tag k='osmAG:areaType' v='%s'/><tag k='name' v='a%d'/>"
                 % ("structure" if i == 0 else "room", i))
        w.append("    <tag k='level' v='1'/>" if i == 0 else "    <tag k='osmAG:parent' v='%d'/>" % (1000000 + i - 1))
        w.append("  </way>")
        ways.append("\n".join(w))
    if deepest_first:
        ways.reverse()
    return "\n".join(lines + ways + ["</osm>", ""])


def corridor_map(doors: int) -> str:
    """One corridor (structure-free, level 1) ``doors`` metres long with a 1 m room above each metre, each room
    joined to the corridor by a door (references by way id).  The corridor has ``doors`` doors."""
    lines = ["<?xml version='1.0' encoding='UTF-8'?>", "<osm version='0.6'>",
             "  <node id='1' lat='%.10f' lon='%.10f'><tag k='name' v='root'/></node>" % (LAT0, LON0)]
    ways = []
    ids = {}

    def node(x, y):
        key = (round(x, 3), round(y, 3))
        if key not in ids:
            ids[key] = len(ids) + 2
            lines.append("  <node id='%d' lat='%.11f' lon='%.11f'/>" % (ids[key], LAT0 + y * _DLAT, LON0 + x * _DLON))
        return ids[key]

    def way(wid, pts, tags, close=True):
        refs = [node(x, y) for x, y in pts]
        if close:
            refs.append(refs[0])
        body = "".join("<nd ref='%d'/>" % r for r in refs) + "".join("<tag k='%s' v='%s'/>" % kv for kv in tags)
        ways.append("  <way id='%d'>%s</way>" % (wid, body))

    bottom = [(float(i), 0.0) for i in range(doors + 1)]
    top = []
    for i in range(doors, -1, -1):
        if i < doors:
            top += [(i + 0.7, 2.0), (i + 0.3, 2.0)]
        top.append((float(i), 2.0))
    way(100, bottom + top, [("osmAG:type", "area"), ("name", "corridor"), ("level", "1")])
    for i in range(doors):
        way(1000 + i, [(float(i), 2.0), (i + 0.3, 2.0), (i + 0.7, 2.0), (i + 1.0, 2.0), (i + 1.0, 3.0),
                       (float(i), 3.0)], [("osmAG:type", "area"), ("name", "room%d" % i), ("level", "1")])
        way(500000 + i, [(i + 0.3, 2.0), (i + 0.7, 2.0)], [("osmAG:type", "passage"), ("osmAG:from", "100"),
                                                          ("osmAG:to", str(1000 + i)), ("level", "1")], close=False)
    return "\n".join(lines + ways + ["</osm>", ""])
