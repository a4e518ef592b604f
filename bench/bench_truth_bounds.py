#!/usr/bin/env python3
"""What the benchmark's own truth model lets any room-by-room search reach within a room budget: the success-rate
ceilings of moved and never-mapped objects on a map, per seed (issue #11's targets read against them).

    /usr/bin/python3 bench/bench_truth_bounds.py MAP [MAP ...] [--seeds 11 23 37 41 53] [--budget 15] [--json]

* **moved**: the generator draws a moved object's room from :func:`osmag_llm.benchmark.truth.
  relocation_probabilities` (the same level with probability 0.75; half of the mass on rooms of a type that holds
  such things, half uniform).  A searcher that knew that distribution, and searched the stale room first (the map
  still puts the object there), finds it within ``budget`` rooms with probability = the sum of the ``budget - 1``
  largest room probabilities; the figure is the mean over the seed's moved objects.
* **never mapped**: the generator puts the object in a uniformly drawn room of one type (any level).  A searcher
  that knew that type exactly finds it within ``budget`` rooms with probability min(1, budget / rooms of the type).

Both are ceilings for a search that finds an object only in the rooms it searches: a search that also sees it on
the way, or from a view into the next room, can do better.  The draws are the generator's own
(:func:`osmag_llm.benchmark.generator.make_world`, the same as ``osmag benchmark make MAP --seed N``).  Not part of
``make test``; figures in docs/evaluation.md.
"""
import argparse
import json
import os
import sys

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(REPO, "src"))

from osmag_llm.benchmark import truth  # noqa: E402
from osmag_llm.benchmark.errors import BenchmarkError  # noqa: E402
from osmag_llm.benchmark.generator import make_world  # noqa: E402
from osmag_llm.map import MapError  # noqa: E402


def bounds(map_path: str, seed: int, budget: int) -> dict:
    w = make_world(map_path, seed)
    moved = []
    for o in w.moved:
        p = sorted(truth.relocation_probabilities(o, w.rooms).values(), reverse=True)
        moved.append(sum(p[:max(0, budget - 1)]))
    typed = {}  # type: dict
    for r in w.rooms:
        typed[r.rtype] = typed.get(r.rtype, 0) + 1
    never = [min(1.0, budget / float(typed[o.room.rtype])) for o in w.added]
    return {"map": os.path.basename(map_path), "seed": seed, "rooms": len(w.rooms),
            "searchable": len([r for r in w.rooms if not r.is_structural()]),
            "moved": len(moved), "moved_ceiling": sum(moved) / len(moved) if moved else None,
            "never_mapped": len(never), "never_mapped_ceiling": sum(never) / len(never) if never else None}


def _fmt(v) -> str:
    return "-" if v is None else "%.2f" % v


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("maps", nargs="+", metavar="MAP", help="osmAG map the benchmarks are made from")
    ap.add_argument("--seeds", type=int, nargs="+", default=[11, 23, 37, 41, 53])
    ap.add_argument("--budget", type=int, default=15, help="rooms a search may visit (default 15, the executive's)")
    ap.add_argument("--json", action="store_true", help="one JSON object per map and seed instead of the table")
    args = ap.parse_args()
    if args.budget < 1:
        ap.error("--budget must be >= 1, got %d" % args.budget)
    for path in args.maps:          # before the table: a missing map is one line, not a header and a line
        if not os.path.isfile(path):
            sys.stderr.write("bench_truth_bounds: %s: no such map file\n" % path)
            return 1
    if not args.json:
        print("%-32s %5s %6s %10s %6s %14s %6s %20s" % ("map", "seed", "rooms", "searchable", "moved",
                                                        "moved ceiling", "never", "never-mapped ceiling"))
    for path in args.maps:
        for seed in args.seeds:
            try:
                b = bounds(path, seed, args.budget)
            except (MapError, BenchmarkError) as exc:      # their text names the file
                sys.stderr.write("bench_truth_bounds: %s\n" % exc)
                return 1
            except OSError as exc:
                sys.stderr.write("bench_truth_bounds: %s: %s\n" % (path, exc.strerror or exc))
                return 1
            if args.json:
                print(json.dumps(b, sort_keys=True))
            else:
                print("%-32s %5d %6d %10d %6d %14s %6d %20s" % (
                    b["map"][:32], seed, b["rooms"], b["searchable"], b["moved"], _fmt(b["moved_ceiling"]),
                    b["never_mapped"], _fmt(b["never_mapped_ceiling"])))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        sys.stderr.write("bench_truth_bounds: interrupted\n")
        sys.exit(130)
