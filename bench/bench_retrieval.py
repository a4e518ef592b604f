#!/usr/bin/env python3
"""Retrieval benchmark (issues 5, 12): offline query latency on a generated 1800-node map (query embedding
included: every query is embedded anew), cold start, and prompt tokens of the simplified map vs the raw .osm file
for each test map and ../shared/maps/*.osm.

    OPENBLAS_NUM_THREADS=1 .ws/venv/bin/python bench/bench_retrieval.py [--nodes 1800] [--queries 200] [--json]
                                                                          [--check]

``--check`` exits 1 when a goal is missed: warm offline query <= 10 ms (median and mean), simplified map >= 10x
fewer tokens than the .osm for every test map with semantic content (the generated latency map is synthetic —
4-vertex rooms, no passages, 30 % viewpoints — and only reported).  Figures go to docs/retrieval.md.
"""
import argparse
import glob
import json
import os
import statistics
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(REPO, "src"))
sys.path.insert(0, os.path.join(REPO, "test", "data", "retrieval"))

from osmag_llm.map import MapError, load_map  # noqa: E402
from osmag_llm.retrieval import RetrievalConfig, Retriever, tokens  # noqa: E402
from osmag_llm.retrieval.prompt import simplified_map  # noqa: E402
import synth_maps  # noqa: E402

QUERIES = ["coffee machine", "where is the oscilloscope?", "screwdriver", "a mug on floor 2", "chair in the kitchen",
           "pillow", "measuring cup", "first aid kit", "toilet paper", "monitor in office 103", "HDMI cable",
           "whiteboard markers on level 1", "fire extinguisher", "stapler", "soap dispenser on floor 3"]


def bench_offline(n_nodes: int, n_queries: int, model_dir: str):
    tmp = tempfile.mkdtemp(prefix="osmag_bench_")
    path = os.path.join(tmp, "generated_%d.osm" % n_nodes)
    with open(path, "w", encoding="utf-8") as f:
        f.write(synth_maps.large_building(n_nodes))
    cache = os.path.join(tmp, "cache")
    cfg = RetrievalConfig(model_dir=model_dir, cache_dir=cache, response_cache=False)
    t0 = time.monotonic()
    m = load_map(path)
    t_load = time.monotonic() - t0
    rt = Retriever(m, cfg)
    rt.warm_up()
    t_cold = time.monotonic() - t0
    off = rt.offline()
    t1 = time.monotonic()
    rt.retrieve(QUERIES[0])
    t_first = time.monotonic() - t1
    # second start: the embedding cache on disk
    t2 = time.monotonic()
    rt2 = Retriever(load_map(path), cfg)
    rt2.warm_up()
    t_cached = time.monotonic() - t2
    assert rt2.offline().cache_hit
    lat = []
    cpu = []   # this thread's CPU time: what the query costs, whatever else runs on the machine
    for i in range(n_queries):
        q = QUERIES[i % len(QUERIES)]
        t = time.monotonic()
        c = time.thread_time()
        r = rt.retrieve(q)
        cpu.append((time.thread_time() - c) * 1000.0)
        lat.append((time.monotonic() - t) * 1000.0)
        assert r.ok, r.message
    lat.sort()
    cpu.sort()
    return {
        "map": "generated (%d semantic nodes: %d objects, %d viewpoints; %d rooms, %d levels; %d texts embedded)"
               % (len(m.semantic_nodes), sum(1 for s in m.semantic_nodes.values() if s.kind == "object"),
                  sum(1 for s in m.semantic_nodes.values() if s.kind == "viewpoint"), len(off.rooms),
                  len(m.levels()), len(off.texts)),
        "semantic_nodes": len(m.semantic_nodes),
        "map_load_s": round(t_load, 3),
        "cold_start_s": round(t_cold, 3),
        "cold_start_with_embedding_cache_s": round(t_cached, 3),
        "first_query_ms": round(t_first * 1000.0, 1),
        "warm_query_ms_median": round(statistics.median(lat), 2),
        "warm_query_ms_mean": round(statistics.mean(lat), 2),
        "warm_query_ms_p95": round(lat[int(0.95 * (len(lat) - 1))], 2),
        "warm_query_ms_max": round(lat[-1], 2),
        "warm_query_cpu_ms_median": round(statistics.median(cpu), 2),
        "warm_query_cpu_ms_mean": round(statistics.mean(cpu), 2),
        "queries": n_queries,
        "generated_osm_path": path,
    }


def bench_tokens(extra_maps):
    paths = [os.path.join(REPO, "maps", "demo_building.osm"),
             os.path.join(REPO, "test", "data", "retrieval", "small_home.osm")]
    paths += sorted(glob.glob(os.path.join(REPO, "test", "data", "maps", "*.osm")))
    paths += extra_maps
    paths += sorted(glob.glob(os.path.abspath(os.path.join(REPO, "..", "shared", "maps", "*.osm"))))
    rows = []
    for p in paths:
        try:
            m = load_map(p)
        except MapError as e:
            rows.append({"map": os.path.relpath(p, REPO), "error": str(e)})
            continue
        with open(p, encoding="utf-8", errors="replace") as f:
            raw = f.read()
        n_raw = tokens.count(raw)
        n_map = tokens.count(simplified_map(m))
        n_rooms = tokens.count(simplified_map(m, with_nodes=False))
        rows.append({"map": os.path.relpath(p, REPO), "semantic_nodes": len(m.semantic_nodes),
                     "areas": len(m.areas), "osm_tokens": n_raw, "simplified_tokens": n_map,
                     "rooms_only_tokens": n_rooms, "ratio": round(n_raw / float(max(1, n_map)), 1)})
    return rows


def _load() -> str:
    try:
        return " ".join("%.2f" % v for v in os.getloadavg())
    except OSError:
        return "?"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nodes", type=int, default=1800)
    ap.add_argument("--queries", type=int, default=200)
    ap.add_argument("--model-dir", default="")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args(argv)
    load0 = _load()
    from osmag_llm.retrieval.embedder import default_model_dir
    md = args.model_dir or default_model_dir()
    off = bench_offline(args.nodes, args.queries, md)
    gen = off.pop("generated_osm_path")
    tok = bench_tokens([gen])
    for r in tok:
        if r["map"].endswith(os.path.basename(gen)):
            r["map"] = "generated_%d.osm" % args.nodes
            r["synthetic"] = True
    out = {"offline": off, "tokens": tok, "token_counter": tokens.method(), "cpus": os.cpu_count(),
           "python": sys.version.split()[0], "load": load0}
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print("offline retriever, %s" % off["map"])
        print("  cold start (load map + embed it + build): %.2f s (map load %.2f s); with the embedding cache: %.2f s"
              % (off["cold_start_s"], off["map_load_s"], off["cold_start_with_embedding_cache_s"]))
        print("  first query %.1f ms; warm query over %d: median %.2f ms, mean %.2f, p95 %.2f, max %.2f"
              % (off["first_query_ms"], off["queries"], off["warm_query_ms_median"], off["warm_query_ms_mean"],
                 off["warm_query_ms_p95"], off["warm_query_ms_max"]))
        print("  warm query CPU time (this thread): median %.2f ms, mean %.2f"
              % (off["warm_query_cpu_ms_median"], off["warm_query_cpu_ms_mean"]))
        print("  (load average 1/5/15 min at start: %s, %s CPUs)" % (out["load"], out["cpus"]))
        print("prompt tokens (%s): raw .osm vs simplified map" % out["token_counter"])
        print("  | map | semantic nodes | .osm tokens | simplified map | rooms only | ratio |")
        print("  |---|---|---|---|---|---|")
        for r in tok:
            if "error" in r:
                print("  | %s | load error: %s |" % (r["map"], r["error"]))
            else:
                print("  | %s | %d | %d | %d | %d | %.1fx |" % (r["map"], r["semantic_nodes"], r["osm_tokens"],
                                                               r["simplified_tokens"], r["rooms_only_tokens"],
                                                               r["ratio"]))
    if args.check:
        bad = []
        if off["warm_query_ms_median"] > 10 or off["warm_query_ms_mean"] > 10:
            bad.append("warm offline query over 10 ms")
        for r in tok:   # the generated latency map is synthetic (see docs/retrieval.md): informational only
            if "error" not in r and r["semantic_nodes"] > 0 and r["ratio"] < 10 and not r.get("synthetic"):
                bad.append("%s: only %.1fx fewer tokens" % (r["map"], r["ratio"]))
        if bad:
            print("GOALS MISSED: " + "; ".join(bad))
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
