#!/usr/bin/env python3
"""Issue #12's retrieval figures on generated benchmarks (``osmag benchmark make`` directories) and the demo map:
per query kind the right room first; for viewpoint-only queries the first node within 3 m of a goal (same level);
for never-mapped objects the right room *type* first: the type of a room the object was placed in, and (second
figure) any type whose ``unmapped`` list in the generator's tables holds the object (``electric fan``: office and
open office; the generator places it in one of them).

    OPENBLAS_NUM_THREADS=1 .ws/venv/bin/python bench/bench_retrieval_kinds.py DIR [DIR ...] [--json]

The room type of a benchmark room is read from its description ("This is a workshop.") against the manifest's
type names (the generator's, not the retriever's tables).  Not part of ``make test``; figures in docs/retrieval.md.
"""
import argparse
import json
import math
import os
import re
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(REPO, "src"))

from osmag_llm.benchmark.tables import ROOM_TYPES  # noqa: E402  (the generator's tables: the truth's side)
from osmag_llm.map import load_map  # noqa: E402
from osmag_llm.retrieval import RetrievalConfig, Retriever  # noqa: E402


def _world_adds(path):
    out = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if line.startswith("- {") and '"x"' in line:
                d = json.loads(line[2:])
                out[d["id"]] = d
    return out


def _room_type(desc, types):
    low = (desc or "").lower()
    hits = [t for t in types if re.search(r"\b" + re.escape(t) + r"\b", low)]
    return max(hits, key=len) if hits else None


def run(d, cache_dir):
    m = load_map(os.path.join(d, "map.osm"))
    rt = Retriever(m, RetrievalConfig(cache_dir=cache_dir, response_cache=False))
    queries = json.load(open(os.path.join(d, "queries.json"), encoding="utf-8"))
    manifest = json.load(open(os.path.join(d, "manifest.json"), encoding="utf-8"))
    types = sorted(manifest["rooms"]["by_type"])
    adds = _world_adds(os.path.join(d, "world.yaml"))
    rtype = {a.name: _room_type(a.description, types) for a in rt.ix.rooms}
    by = {}
    for q in queries:
        res = rt.retrieve(q["query"])
        k = q["kind"]
        ok_names = {r["name"] for r in q["rooms"]}
        first = res.nodes[0] if res.nodes else None
        row = by.setdefault(k, {"n": 0, "room": 0, "node3m": 0, "node_n": 0, "type": 0, "type_listed": 0})
        row["n"] += 1
        row["room"] += int(first is not None and first.room_name in ok_names)
        if k == "viewpoint_only" and first is not None:
            goals = [adds[g] for g in q.get("goals", []) if g in adds]
            if goals:
                row["node_n"] += 1
                row["node3m"] += int(any(g["level"] == first.level.split(";")[0]
                                         and math.hypot(g["x"] - first.x, g["y"] - first.y) <= 3.0 for g in goals))
        if k == "unmapped" and first is not None:
            want = {rtype.get(r["name"]) for r in q["rooms"]} - {None}
            listed = want | {t for t, spec in ROOM_TYPES.items() if q.get("object") in spec.get("unmapped", ())}
            row["type"] += int(rtype.get(first.room_name) in want)
            row["type_listed"] += int(rtype.get(first.room_name) in listed)
    return by


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--cache-dir", default="none")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    out = {}
    for d in a.dirs:
        out[d] = run(d, a.cache_dir)
    if a.json:
        print(json.dumps(out, indent=1))
        return 0
    print("| benchmark | static | constrained | viewpoint-only room / node ≤ 3 m | unmapped room / type (placed / "
          "listed) |")
    print("|---|---|---|---|---|")
    for d, by in out.items():
        def f(k, key="room", n="n"):
            r = by.get(k)
            return "%d/%d" % (r[key], r[n]) if r else "–"
        print("| %s | %s | %s | %s / %s | %s / %s / %s |" % (os.path.basename(d.rstrip("/")), f("static"),
              f("constrained"), f("viewpoint_only"), f("viewpoint_only", "node3m", "node_n"), f("unmapped"),
              f("unmapped", "type"), f("unmapped", "type_listed")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
