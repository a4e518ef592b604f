#!/usr/bin/env python3
"""Generate the project's demo semantic-osmAG map (maps/demo_building.osm) from a declarative layout in metres.

The layout (areas as corner lists, doors as wall segments, object nodes, viewpoints, retrieval ground truth) is
data, ``tools/demo_map/layout.json``, written in a building-local frame (u east, v north, metres, building
south-west outer corner at (0, 0)).  The osmAG metric frame is the ENU tangent plane at the node tagged
``name=root``; the building's south-west corner sits at ``building_offset`` in that frame, so osmAG x = u + 2,
y = v + 2.

What the generator does, deterministically (same bytes on every run):
  * deduplicates every wall vertex by position (one node per position, shared across levels, as JOSM maps of
    real stacked floors do), builds each area ring from its corners plus every corner of another area on the
    same level(s) lying on its walls plus the end nodes of its own passages, so adjacent areas share nodes and
    each passage's two nodes are consecutive vertices of both its areas' rings;
  * converts metres to WGS84 lat/lon with an exact inverse of the ENU tangent plane (Newton iteration on the
    exact geodetic -> ECEF -> ENU forward map, h = 0) and asserts the round trip is < 1 mm;
  * self-checks the layout (closed rings, partition of each floor by its rooms, passages on shared walls,
    semantic nodes inside their rooms, viewpoint clearance, reachability, unique names, query ground truth)
    and exits with status 1 and a clear message on the first failure;
  * writes the OSM file (JOSM style) atomically; optionally the retrieval ground truth JSON and the Markdown
    description (both generated from the same data, so they cannot drift).

Files: ``demo_map/layout.py`` reads and validates the data, ``demo_map/geodesy.py`` (metres -> lat/lon, on the
map model's ``osmag_llm.map.geo``), ``demo_map/builder.py`` (rings, shared nodes, ids), ``demo_map/checks.py`` (the
self-checks), ``demo_map/writers.py`` (OSM, ground truth JSON), ``demo_map/doc.py`` (the Markdown description).
Python 3.8 compatible; standard library plus this repository's ``src/osmag_llm`` (geometry and geodesy).

    tools/make_demo_map.py                      # writes maps/demo_building.osm
    tools/make_demo_map.py --all                # also maps/demo_building_queries.json and maps/demo_building.md
    tools/make_demo_map.py --check              # exit 1 if any committed file differs from what would be written
    tools/make_demo_map.py --out /tmp/x.osm     # elsewhere
"""
import argparse
import os
import sys
import tempfile
from typing import List, Optional

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
if os.path.join(REPO, "src") not in sys.path:
    sys.path.insert(0, os.path.join(REPO, "src"))

from demo_map.builder import DemoMap  # noqa: E402  (after the path set-up)
from demo_map.checks import check  # noqa: E402
from demo_map.doc import doc_markdown  # noqa: E402
from demo_map.layout import DEFAULT_LAYOUT, Layout, LayoutError  # noqa: E402
from demo_map.writers import osm_text, queries_json  # noqa: E402

DEFAULT_OSM = os.path.join(REPO, "maps", "demo_building.osm")
DEFAULT_QUERIES = os.path.join(REPO, "maps", "demo_building_queries.json")
DEFAULT_DOC = os.path.join(REPO, "maps", "demo_building.md")


def build(layout_path=DEFAULT_LAYOUT):
    # type: (str) -> DemoMap
    """Read the layout, build the map (rings, semantic nodes, ids) and self-check it; LayoutError on a failure."""
    m = DemoMap(Layout(layout_path))
    m.build_rings()
    m.build_semantics()
    m.assign_ids()
    check(m)
    return m


def write_atomic(path, text):
    # type: (str, str) -> None
    d = os.path.dirname(os.path.abspath(path)) or "."
    if not os.path.isdir(d):
        os.makedirs(d)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main(argv=None):
    # type: (Optional[List[str]]) -> int
    ap = argparse.ArgumentParser(
        description="Generate the demo semantic-osmAG map (two-storey office building) from the declarative "
                    "layout data (tools/demo_map/layout.json), self-check it, and write it atomically.")
    ap.add_argument("--out", default=None, help="OSM output path (default: maps/demo_building.osm)")
    ap.add_argument("--queries-out", default=None, help="also write the retrieval ground truth JSON here")
    ap.add_argument("--doc-out", default=None, help="also write the Markdown description here")
    ap.add_argument("--all", action="store_true",
                    help="write all three files to their default paths under maps/ (unless given)")
    ap.add_argument("--check", action="store_true",
                    help="write nothing; exit 1 if the committed files differ from the generated ones")
    ap.add_argument("--stdout", action="store_true", help="print the OSM to standard output instead")
    ap.add_argument("--layout", default=DEFAULT_LAYOUT, help="layout data (default: tools/demo_map/layout.json)")
    args = ap.parse_args(argv)
    try:
        m = build(args.layout)
    except LayoutError as e:
        sys.stderr.write("make_demo_map: layout check failed: %s\n" % e)
        return 1
    osm, queries, doc = osm_text(m), queries_json(m), doc_markdown(m)
    if args.check:
        stale = []
        for path, text in ((args.out or DEFAULT_OSM, osm), (args.queries_out or DEFAULT_QUERIES, queries),
                           (args.doc_out or DEFAULT_DOC, doc)):
            try:
                with open(path, encoding="utf-8") as f:
                    if f.read() != text:
                        stale.append(path)
            except IOError:
                stale.append(path)
        for p in stale:
            sys.stderr.write("make_demo_map: %s is stale or missing; run tools/make_demo_map.py --all\n" % p)
        return 1 if stale else 0
    if args.stdout:
        sys.stdout.write(osm)
        return 0
    outputs = [(args.out or DEFAULT_OSM, osm)]
    qpath = args.queries_out or (DEFAULT_QUERIES if args.all else None)
    dpath = args.doc_out or (DEFAULT_DOC if args.all else None)
    if qpath:
        outputs.append((qpath, queries))
    if dpath:
        outputs.append((dpath, doc))
    for path, text in outputs:
        write_atomic(path, text)
    n_obj = sum(1 for s in m.semantics if s.kind == "object")
    sys.stderr.write("make_demo_map: %d areas, %d passages, %d object nodes, %d viewpoints -> %s\n" % (
        len(m.areas), len(m.passages), n_obj, len(m.semantics) - n_obj, ", ".join(p for p, _ in outputs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
