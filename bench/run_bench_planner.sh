#!/usr/bin/env bash
# Planner benchmark (docs/navigation.md, "Benchmark"): far room-to-room plans, full A* vs hierarchical, on the demo
# map, every map of ../shared/maps (when present) and a synthetic 150-area 2-level map (bench/make_bench_map.py);
# then the same pairs with navfn / global_planner when osmag_bench_planner_navfn was built (navigation found).
#
#   bench/run_bench_planner.sh [--pairs K] [--resolution R]      (after `make build`)
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
BIN="${OSMAG_LLM_BIN_DIR:-$ROOT/.ws/catkin/devel/lib/osmag_llm}"
ARGS=("$@")
if [[ ! -x "$BIN/osmag_bench_planner" ]]; then
  echo "run_bench_planner: $BIN/osmag_bench_planner is not built (make build)" >&2
  exit 2
fi
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
/usr/bin/python3 "$HERE/make_bench_map.py" "$TMP/bench150.osm" >&2
MAPS=("$ROOT/maps/demo_building.osm")
if [[ -d "$ROOT/../shared/maps" ]]; then
  for m in "$ROOT"/../shared/maps/*.osm; do MAPS+=("$m"); done
fi
MAPS+=("$TMP/bench150.osm")
echo "# osmag_bench_planner ($(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
"$BIN/osmag_bench_planner" "${ARGS[@]}" "${MAPS[@]}"
if [[ -x "$BIN/osmag_bench_planner_navfn" ]]; then
  echo
  echo "# osmag_bench_planner_navfn"
  "$BIN/osmag_bench_planner_navfn" "${ARGS[@]}" "$ROOT/maps/demo_building.osm" \
    $( [[ -f "$ROOT/../shared/maps/shanghaitech_d2_1_2F_3F.osm" ]] && echo "$ROOT/../shared/maps/shanghaitech_d2_1_2F_3F.osm" ) \
    "$TMP/bench150.osm"
else
  echo "# osmag_bench_planner_navfn not built (navfn / global_planner not found at configure time)"
fi
