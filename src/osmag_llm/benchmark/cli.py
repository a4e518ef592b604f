"""``osmag benchmark make MAP --seed N --out DIR``: a semantic benchmark from an osmAG map (docs/evaluation.md)."""
import sys
import time


def add_parser(sub) -> None:
    sp = sub.add_parser("benchmark", help="semantic benchmarks from any osmAG map (osmag benchmark make)",
                        description="Semantic benchmarks for retrieval and search evaluation; see "
                                    "docs/evaluation.md, \"Benchmarks\". A development aid, not an acceptance test.")
    bsub = sp.add_subparsers(dest="bench_cmd", metavar="make")
    mk = bsub.add_parser("make", help="generate a benchmark directory from a map and a seed",
                         description="Typed rooms, descriptions, object nodes, viewpoints, a world truth that "
                                     "differs from the map (moved / removed / never-mapped objects) and validated "
                                     "query files; writes map.osm, world.yaml, queries.json, manifest.json to DIR. "
                                     "Byte-identical for one seed.")
    mk.add_argument("map", help="osmAG .osm file (existing semantic nodes are dropped)")
    mk.add_argument("--seed", type=int, required=True, help="random seed (the output is a function of map + seed)")
    mk.add_argument("--out", required=True, help="new or empty directory (never the map itself)")
    mk.add_argument("--per-kind", type=int, default=20,
                    help="queries per kind: static, (o,r), (o,r,f), relocated, unmapped, viewpoint-only (default 20; "
                         "fewer when the map has too few candidates)")
    mk.add_argument("--moved", type=int, default=None, help="objects to move (default per-kind + 5)")
    mk.add_argument("--never-mapped", type=int, default=None, help="never-mapped objects (default per-kind + 5)")
    mk.add_argument("--removed", type=float, default=0.05, help="share of other mapped objects removed (default 0.05)")
    mk.add_argument("--max-mb", type=float, default=200.0, help="refuse map files larger than this (default 200)")
    mk.add_argument("-q", "--quiet", action="store_true", help="no summary line")
    mk.set_defaults(fn=cmd_make)
    sp.set_defaults(fn=lambda a: (sp.print_help(), 2)[1])


def cmd_make(args) -> int:
    from .errors import BenchmarkError
    from .generator import make_benchmark
    from .output import check_out_dir, write_benchmark
    for name, v in (("--per-kind", args.per_kind), ("--moved", args.moved), ("--never-mapped", args.never_mapped)):
        if v is not None and v < (1 if name == "--per-kind" else 0):
            raise BenchmarkError("%s must be >= %d, got %d" % (name, 1 if name == "--per-kind" else 0, v))
    if not (args.max_mb > 0 and args.max_mb < 1e6):
        raise BenchmarkError("--max-mb must be in (0, 1e6), got %r" % args.max_mb)
    check_out_dir(args.out, args.map)        # before the work
    t0 = time.time()
    b = make_benchmark(args.map, args.seed, per_kind=args.per_kind, n_moved=args.moved, n_added=args.never_mapped,
                       p_removed=args.removed, max_bytes=int(args.max_mb * 1024 * 1024))
    write_benchmark(b, args.out, args.map)
    if not args.quiet:
        mf = b.manifest
        sys.stdout.write("%s: %d rooms, %d objects (%d moved, %d removed), %d never mapped, %d viewpoints, "
                         "queries %s; %.1f s\n" % (args.out, mf["rooms"]["filled"], mf["objects"]["mapped"],
                                                   mf["objects"]["moved"], mf["objects"]["removed"],
                                                   mf["objects"]["never_mapped"], mf["viewpoints"],
                                                   ", ".join("%s %d" % kv for kv in mf["queries"].items()),
                                                   time.time() - t0))
    return 0
