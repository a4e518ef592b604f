"""``scripts/eval_sim_search``: SR / SPL / DIR of the simulated search per query kind, with the baseline sweep on
the same episodes (docs/evaluation.md, "Simulated search").  ROS-free; needs ``osmag_plan`` built."""
import argparse
import os
import sys
import time
from typing import List, Optional, Tuple

_W = {}   # the worker's Evaluator (one planner process and one retriever per worker)


class UsageError(ValueError):
    pass


def build_parser() -> argparse.ArgumentParser:
    from ..resources import resource_path
    ap = argparse.ArgumentParser(prog="eval_sim_search", description=__doc__.split("\n")[0])
    ap.add_argument("--world", default=resource_path("config/sim/worlds/demo_building.yaml", "file"),
                    help="world file (osmag_llm.sim.world format; a benchmark's world.yaml)")
    ap.add_argument("--queries", default=resource_path("maps/demo_building_queries.json", "file"),
                    help="query file (docs/evaluation.md format; goals by world-object id when given)")
    ap.add_argument("--no-query-file", action="store_true", help="only the --query entries")
    ap.add_argument("--query", action="append", default=[], help="extra query (repeatable; kind 'extra')")
    ap.add_argument("--range", type=float, default=4.0, help="detector range, m (default 4: the pinned detector)")
    ap.add_argument("--max-nodes", type=int, default=0, help="executive max_nodes (0 = all)")
    ap.add_argument("--planner", choices=("full", "hierarchical"), default="full",
                    help="osmag_plan mode (default full A*)")
    ap.add_argument("--resolution", type=float, default=0.05,
                    help="planner grid resolution, m (default 0.05; 0.1 is ~3.5x faster on building-sized maps)")
    ap.add_argument("--planner-binary", default="", help="osmag_plan to use (default: $OSMAG_PLAN, else the build's)")
    ap.add_argument("--start", help="x,y,level: the start pose of every episode (default: the world's robot)")
    ap.add_argument("--start-room", help="NAME@LEVEL: start at a free point of that room")
    ap.add_argument("--per-level-start", action="store_true",
                    help="an episode with no goal on the start level starts on its goal's level instead, in the "
                         "area with the most doors (otherwise it is skipped: other level)")
    ap.add_argument("--executive-config", help="YAML with executive parameters (config/executive.yaml; keys that "
                                               "are not ExecutiveConfig fields are ignored)")
    ap.add_argument("--no-sweep", action="store_true", help="do not run the baseline sweep")
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (each with its planner; default 1)")
    ap.add_argument("--limit", type=int, default=0, help="only the first N queries (0 = all)")
    ap.add_argument("--json", help="write episodes + summaries as JSON")
    ap.add_argument("--markdown", help="write the summary table as Markdown")
    ap.add_argument("--png", metavar="DIR", help="one floor plan per episode in DIR: start, path driven, nodes "
                                                 "visited coloured by outcome, the object (matplotlib)")
    ap.add_argument("-q", "--quiet", action="store_true", help="no per-episode lines")
    return ap


def _parse_start(a, world) -> Optional[Tuple[float, float, str]]:
    levels = world.levels()
    if a.start and a.start_room:
        raise UsageError("--start and --start-room exclude each other")
    if a.start:
        bits = a.start.split(",")
        try:
            x, y = float(bits[0]), float(bits[1])
        except (ValueError, IndexError):
            raise UsageError("--start %r: expected x,y,level" % a.start)
        if len(bits) != 3 or bits[2] not in levels or x != x or y != y or abs(x) > 1e7 or abs(y) > 1e7:
            raise UsageError("--start %r: expected x,y,level with level one of %s" % (a.start, ", ".join(levels)))
        return (x, y, bits[2])
    if a.start_room:
        from ..executive import types as t
        from ..executive.approach import MapApproacher
        name, _, lv = a.start_room.rpartition("@")
        hits = [ar for ar in world.osm_map.areas.values() if ar.name == name and lv in ar.levels]
        if not name or not hits:
            raise UsageError("--start-room %r: no area named %r on level %r (NAME@LEVEL)" % (a.start_room, name, lv))
        try:
            p = MapApproacher(world.osm_map).approach(t.ResponseNode(hits[0].sid, name, lv, hits[0].sid, "room",
                                                                     name, 0.0, 0.0))
        except t.StepError as e:
            raise UsageError("--start-room %r: no free point in it: %s" % (a.start_room, e))
        return (p.x, p.y, lv)
    return None


def _exec_config(path: str, max_nodes: int):
    from ..executive.search import ExecutiveConfig
    d = {}
    if path:
        import yaml
        try:
            with open(path) as f:
                raw = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError) as e:
            raise UsageError("--executive-config %s: %s" % (path, e))
        if not isinstance(raw, dict):
            raise UsageError("--executive-config %s: not a mapping" % path)
        fields = set(vars(ExecutiveConfig()).keys())
        d = {k: v for k, v in raw.items() if k in fields}
    if max_nodes:
        d["max_nodes"] = max_nodes
    return ExecutiveConfig.from_dict(d)


def _make_evaluator(a, binary):
    from ..retrieval import RetrievalConfig, Retriever
    from ..sim.world import load_world
    from .planner_client import BatchPlanner
    from .sim_search import Evaluator, executive_retriever
    world = load_world(a.world)
    start = _parse_start(a, world)
    planner = BatchPlanner(binary, world.map_path, hierarchical=(a.planner == "hierarchical"),
                           extra_args=["--resolution", "%g" % a.resolution])
    rt = Retriever(world.osm_map, RetrievalConfig(response_cache=False))
    rt.warm_up()
    return Evaluator(world, planner, executive_retriever(rt, world.osm_map), _exec_config(a.executive_config,
                                                                                         a.max_nodes),
                     a.range, start, a.per_level_start, not a.no_sweep)


def _init_worker(a, binary):
    _W["ev"] = _make_evaluator(a, binary)


def _run_one(spec):
    return _W["ev"].run(spec)


def _line(rs) -> str:
    r = rs[0]
    if r.skip:
        return "%-50s skipped: %s" % (r.spec.query[:50], r.skip)
    s = rs[1] if len(rs) > 1 else None
    return "%-50s %-16s %-9s l=%6.1f p=%6.1f nodes=%d%s" % (
        r.spec.query[:50], r.spec.kind, r.outcome, r.shortest_m, r.path_m, r.nodes_visited,
        "  sweep: %s p=%.1f rooms=%d" % ("found" if s.found else "no", s.path_m, s.nodes_visited) if s else "")


def main(argv: Optional[List[str]] = None) -> int:
    a = build_parser().parse_args(argv)
    from ..llm.venv import add_workspace_venv
    add_workspace_venv()        # onnxruntime / tokenizers live in .ws/venv when started by /usr/bin/python3
    try:
        return _main(a)
    except (UsageError, ValueError, OSError) as e:
        sys.stderr.write("eval_sim_search: error: %s\n" % e)
        return 2 if isinstance(e, UsageError) else 1
    except KeyboardInterrupt:
        return 130


def _main(a) -> int:
    from ..map.xml_io import output_problem, write_atomic
    from ..retrieval.embedder import ModelDirError
    from .metrics import label_matches
    from .planner_client import PlannerError, find_planner
    from ..cli.outputs import refuse_inputs
    from .queries import load_queries, parse_queries
    from .search_report import search_json, search_markdown
    from .sim_search import skipped, specs_from_queries, summary
    if a.jobs < 1 or a.jobs > 64:
        raise UsageError("--jobs must be in [1, 64]")
    if not (0 < a.range <= 50):
        raise UsageError("--range must be in (0, 50] m")
    if not (0.01 <= a.resolution <= 0.5):
        raise UsageError("--resolution must be in [0.01, 0.5] m")
    if a.limit < 0 or a.max_nodes < 0:
        raise UsageError("--limit and --max-nodes must be >= 0")
    try:
        refuse_inputs({"--json": a.json, "--markdown": a.markdown}, {"world": a.world, "query file": a.queries})
    except ValueError as e:
        raise UsageError(str(e))
    for out in (a.json, a.markdown):
        if out and output_problem(out):          # before the run, not after its minutes
            raise UsageError("%s: %s" % (out, output_problem(out)))
    if a.png:
        from .plots import plots_available
        if plots_available(a.png):
            raise UsageError("--png: %s" % plots_available(a.png))
    binary = find_planner(a.planner_binary)
    if not binary:
        sys.stderr.write("eval_sim_search: osmag_plan is not built (tools/setup.sh build), or --planner-binary / "
                         "$OSMAG_PLAN is not an executable\n")
        return 2
    t0 = time.time()
    try:
        ev = _make_evaluator(a, binary)
    except ModelDirError as e:
        sys.stderr.write("eval_sim_search: error: offline retriever unusable: %s\n" % e)
        return 1
    except PlannerError as e:
        sys.stderr.write("eval_sim_search: error: %s\n" % e)
        return 1
    queries = [] if a.no_query_file else load_queries(a.queries)
    if a.query:
        queries += parse_queries([{"query": q, "kind": "static", "object": q, "rooms": ["-"]} for q in a.query])
    specs = specs_from_queries(queries, ev.world)
    for s, q in zip(specs, queries):
        if q.rooms == ["-"]:
            from ..executive.search import object_of_query
            s.object = object_of_query(q.query)
            s.kind = "extra"
            s.goal_ids = [o.id for o in ev.world.objects if label_matches(s.object, o.label)]
    if a.limit:
        specs = specs[:a.limit]
    results = []
    try:
        if a.jobs == 1:
            for i, spec in enumerate(specs):
                rs = ev.run(spec)
                results += rs
                _progress(i + 1, len(specs), rs, t0, a.quiet)
        else:
            import multiprocessing as mp
            ev.planner.close()
            with mp.get_context("fork").Pool(a.jobs, _init_worker, (a, binary)) as pool:
                for i, rs in enumerate(pool.imap(_run_one, specs)):
                    results += rs
                    _progress(i + 1, len(specs), rs, t0, a.quiet)
    except PlannerError as e:
        sys.stderr.write("eval_sim_search: error: %s\n" % e)
        return 1
    finally:
        if a.jobs == 1:
            ev.planner.close()
    ex, sw, sk = summary(results, "executive"), summary(results, "sweep"), skipped(results)
    if not ex:
        sys.stderr.write("eval_sim_search: no episode (%s)\n" % (", ".join("%d %s" % (n, w) for w, n in sk.items())
                                                                or "no query"))
        return 1
    md = search_markdown(ex, sw, sk)
    sys.stdout.write("\n" + md)
    wall = time.time() - t0
    meta = {"world": os.path.basename(a.world), "queries_file": os.path.basename(a.queries),
            "planner": a.planner, "resolution_m": a.resolution, "range_m": a.range,
            "planner_ms": round(sum(r.planner_ms for r in results), 1), "jobs": a.jobs, "wall_s": round(wall, 1),
            "episodes": ex["all"]["n"], "per_level_start": a.per_level_start}
    sys.stdout.write("episodes %d (skipped %d); SR %.3f; SPL %.3f; DIR %s; %.0f s wall, %d job(s)\n" % (
        ex["all"]["n"], sum(sk.values()), ex["all"]["sr"], ex["all"]["spl"],
        "–" if ex["all"]["dir"] is None else "%.3f" % ex["all"]["dir"], wall, a.jobs))
    if a.json:
        write_atomic(a.json, (search_json(results, ex, sw, sk, meta) + "\n").encode("utf-8"))
    if a.markdown:
        write_atomic(a.markdown, md.encode("utf-8"))
    if a.png:
        from .plots import episode_plots, floor_plan
        recs = [r.plot for r in results if r.method == "executive" and r.plot]
        floors = dict((lv, floor_plan(ev.world.osm_map, lv)) for lv in sorted(set(x["level"] for x in recs)))
        out = episode_plots(recs, floors, a.png, inputs=[a.world, a.queries])
        sys.stderr.write("eval_sim_search: %d episode plots in %s\n" % (len(out), a.png))
    return 0


def _progress(i, n, rs, t0, quiet) -> None:
    el = time.time() - t0
    sys.stderr.write("[%d/%d %.0f s] %s\n" % (i, n, el, _line(rs)) if not quiet else
                     "[%d/%d %.0f s]\r" % (i, n, el))
    sys.stderr.flush()
