"""``osmag``: inspect, validate and use semantic-osmAG maps.  Run ``osmag --help`` or ``osmag SUBCOMMAND --help``.

Python subcommands: info, validate, strip, align, dump, retrieve.  C++ subcommands (render, plan) run their catkin
binaries.
"""
import argparse
import gc
import json
import os
import sys
from typing import List, Optional

from ..map import MapError, load_map
from ..map.levels import sorted_levels
from .native import run_native
from .numbers import finite_float, max_mb, mb_to_bytes

NATIVE = {"render": "osmag_render", "plan": "osmag_plan"}


class _Keep:
    """``on``: ``main(fast_exit=True)`` runs a map command, whose maps stay alive until ``os._exit``."""
    on = False
    maps = []  # type: list


def _load(path: str, max_mb: float):
    m = load_map(path, max_bytes=mb_to_bytes(max_mb))
    if _Keep.on:
        _Keep.maps.append(m)
    return m


def cmd_info(args) -> int:
    m = _load(args.map, args.max_mb)
    if args.json:
        from ..map.canonical import dump_model
        d = dump_model(m)
        d.pop("nodes")
        d["warnings"] = [str(w) for w in m.warnings]
        print(json.dumps(d, indent=1))
        return 0
    x0, y0, x1, y1 = m.bbox()
    print("map: %s" % m.path)
    print("origin: lat %.9f lon %.9f (%s)" % (m.origin_lat, m.origin_lon,
                                               "node name=root" if m.origin_source == "root" else "first node"))
    levels = m.levels()
    print("levels: %d (%s)" % (len(levels), ", ".join(levels)))
    print("bbox: x %.2f .. %.2f m, y %.2f .. %.2f m (%.1f x %.1f m)" % (x0, x1, y0, y1, x1 - x0, y1 - y0))
    print("areas: %d" % len(m.areas))
    for level in levels:
        by_type = {}  # type: dict
        for a in m.areas_on_level(level):
            by_type[a.area_type or "untyped"] = by_type.get(a.area_type or "untyped", 0) + 1
        print("  level %s: %s" % (level, ", ".join("%d %s" % (n, t) for t, n in sorted(by_type.items()))))
    edges = m.graph_edges()
    half = sum(1 for p in m.passages.values() if (p.from_area is None) != (p.to_area is None))
    print("passages: %d (passage graph: %d edges between two areas, %d with one side only, %d unplaced)"
          % (len(m.passages), len(edges), half,
             sum(1 for p in m.passages.values() if p.from_area is None and p.to_area is None)))
    for level in levels:
        print("  level %s: %d passages" % (level, len(m.passages_on_level(level))))
    obj = sum(1 for s in m.semantic_nodes.values() if s.kind == "object")
    print("semantic nodes: %d objects, %d viewpoints; %d rooms described"
          % (obj, len(m.semantic_nodes) - obj, sum(1 for a in m.areas.values() if a.description)))
    if m.furniture:
        print("furniture ways: %d" % len(m.furniture))
    r = m.ref_stats
    print("references: %d by id, %d by name, %d inferred, %d unresolved" % (r.by_id, r.by_name, r.inferred,
                                                                              r.unresolved))
    codes = m.warning_codes()
    print("warnings: %d%s" % (len(m.warnings), (" (" + ", ".join("%s %d" % kv for kv in sorted(codes.items())) + ")")
                              if codes else ""))
    if args.verbose:
        for w in m.warnings:
            print("  " + str(w))
    return 0


def cmd_validate(args) -> int:
    try:
        m = _load(args.map, args.max_mb)
    except MapError as e:
        print("error: %s" % e)
        return 1
    for w in m.warnings:
        print("warning: %s" % w)
    print("%s: %d warnings" % (args.map, len(m.warnings)))
    return 1 if m.warnings else 0


def cmd_strip(args) -> int:
    from ..simplified_map import simplified_map_text
    sys.stdout.write(simplified_map_text(_load(args.map, args.max_mb), with_nodes=not args.rooms_only))
    return 0


def cmd_dump(args) -> int:
    from ..map.canonical import dump_model
    print(json.dumps(dump_model(_load(args.map, args.max_mb)), indent=1, sort_keys=True))
    return 0


def cmd_align(args) -> int:
    from ..align import estimate, read_pairs
    import math
    pairs = []
    if args.pairs:
        pairs = read_pairs(args.pairs)
    for p in args.pair or []:
        pairs.append(((p[0], p[1]), (p[2], p[3])))
    t, res = estimate([a for a, _ in pairs], [b for _, b in pairs], with_scale=args.scale)
    for (a, b), r in zip(pairs, res):
        print("map (%.3f, %.3f) -> osmag (%.3f, %.3f): residual %.3f m" % (a[0], a[1], b[0], b[1], r))
    rms = math.sqrt(sum(r * r for r in res) / len(res))
    print("map -> osmag: x %.4f y %.4f yaw %.6f rad (%.3f deg) scale %.6f; rms residual %.3f m"
          % (t.x, t.y, t.yaw, math.degrees(t.yaw), t.scale, rms))
    print("rosparam: {map_to_osmag: {x: %.4f, y: %.4f, yaw: %.6f, scale: %.6f}}" % (t.x, t.y, t.yaw, t.scale))
    return 0


MAP_COMMANDS = ("info", "validate", "strip", "dump")


def build_parser(only_map_commands: bool = False) -> argparse.ArgumentParser:
    """The whole command line; ``only_map_commands``: just the map-model subcommands (``osmag info MAP`` then
    skips importing retrieval, enrichment, evaluation, the executive and numpy: ~0.15 s of every call)."""
    p = argparse.ArgumentParser(prog="osmag", description="Inspect, validate and use semantic-osmAG maps.")
    sub = p.add_subparsers(dest="cmd", metavar="SUBCOMMAND")

    def with_map(name, help_, fn):
        sp = sub.add_parser(name, help=help_, description=help_)
        sp.add_argument("map", help="osmAG .osm file")
        sp.add_argument("--max-mb", type=max_mb, default=200.0,
                        help="refuse files larger than this, MB in (0, 1e6] (default 200)")
        sp.set_defaults(fn=fn, loads_one_map=True)
        return sp

    sp = with_map("info", "levels, areas by type, passages, semantic nodes, bbox, reference resolution, warnings",
                  cmd_info)
    sp.add_argument("-v", "--verbose", action="store_true", help="list every warning")
    sp.add_argument("--json", action="store_true", help="machine-readable model summary")
    with_map("validate", "check a map: exit 0 when clean, 1 with warnings or errors (listed)", cmd_validate)
    sp = with_map("strip", "print the simplified text map an LLM sees (no coordinates, no polygons)", cmd_strip)
    sp.add_argument("--rooms-only", action="store_true", help="rooms and descriptions only (two-stage prompt)")
    with_map("dump", "canonical JSON of the whole model (used by the C++/Python agreement test)", cmd_dump)
    if only_map_commands:
        return p
    sp = sub.add_parser("align", help="estimate the map -> osmag transform from >= 2 point correspondences",
                        description="Least-squares map -> osmag transform (x, y, yaw[, scale]) from pairs of the "
                                    "same point in the robot's map frame and in the osmag frame; prints residuals.")
    sp.add_argument("--pair", nargs=4, type=finite_float, action="append",
                    metavar=("MAP_X", "MAP_Y", "OSMAG_X", "OSMAG_Y"))
    sp.add_argument("--pairs", help="file with one 'map_x map_y osmag_x osmag_y' per line ('#' comments)")
    sp.add_argument("--scale", action="store_true", help="also estimate a scale factor")
    sp.set_defaults(fn=cmd_align)
    from ..retrieval.cli import add_parser as add_retrieve_parser
    add_retrieve_parser(sub)
    from ..enrichment.cli import add_parser as add_enrich_parser
    add_enrich_parser(sub)
    from ..evaluation.cli import add_parser as add_eval_parser
    add_eval_parser(sub)
    from ..executive.history_cli import add_parser as add_history_parser
    add_history_parser(sub)
    from ..benchmark.cli import add_parser as add_benchmark_parser
    add_benchmark_parser(sub)
    for name in NATIVE:
        s = sub.add_parser(name, help="(C++) see `osmag %s --help`" % name, add_help=False)
        s.set_defaults(native=name)
    return p


def main(argv: Optional[List[str]] = None, fast_exit: bool = False) -> int:
    """Runs one command and returns its exit code.  ``fast_exit`` (the ``osmag`` script): a map command (info,
    validate, strip, dump) flushes its output and ends the process with ``os._exit``, so the millions of objects of
    a large map are not freed one by one (0.15-0.4 s at 50,000 rooms: docs/hardening.md "Scale")."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in NATIVE:
        return run_native(argv[0], NATIVE[argv[0]], argv[1:])
    parser = build_parser(only_map_commands=bool(argv) and argv[0] in MAP_COMMANDS)
    args = parser.parse_args(argv)
    if not getattr(args, "fn", None):
        parser.print_help()
        return 2
    one_map = getattr(args, "loads_one_map", False)
    if one_map:
        # One map, one answer, exit: the model holds millions of objects and no cycles, and every collection of
        # the cyclic gc would walk them all again (0.5 s and more at 50,000 rooms; docs/hardening.md "Scale").
        gc.disable()
    _Keep.on, _Keep.maps = one_map and fast_exit, []
    rc = _run(args)
    if _Keep.on:
        _exit_now(rc)
    return rc


def _exit_now(rc: int) -> None:
    """Flushes stdout / stderr and ends the process without tearing the kept maps down.  A reader that closed the
    pipe early is not an error (as in :func:`_run`); output that could not be written (a full disk) is."""
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        pass
    except OSError as e:
        sys.stderr.write("osmag: error: writing the output: %s\n" % e)
        rc = rc or 1
    try:
        sys.stderr.flush()
    except OSError:
        pass
    os._exit(rc)


def _run(args) -> int:
    try:
        return args.fn(args)
    except MapError as e:
        sys.stderr.write("osmag %s: error: %s\n" % (args.cmd, e))
        return 1
    except BrokenPipeError:  # e.g. `osmag strip MAP | head`: not an error
        try:
            sys.stdout = open(os.devnull, "w")
        except OSError:
            pass
        return 0
    except (ValueError, OSError) as e:
        sys.stderr.write("osmag %s: error: %s\n" % (args.cmd, e))
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main(fast_exit=True))
