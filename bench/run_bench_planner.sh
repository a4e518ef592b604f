#!/usr/bin/env bash
# Planner benchmark (docs/navigation.md, "Benchmark"): seeded room pairs on the demo map, every map of ../shared/maps
# (when present), a synthetic building (bench/make_bench_map.py) and any extra maps given; osmag_bench_planner
# (hierarchical cold / warm vs full A*), then osmag_bench_planner_navfn (OsmagGlobalPlanner vs navfn and
# global_planner through makePlan on the same costmap) when it was built (navigation found at configure time).
#
#   bench/run_bench_planner.sh [--pairs K] [--resolution R] [--bin DIR] [--no-navfn] [EXTRA.osm ...]
#
# --bin: the directory of the binaries (default .ws/catkin/devel/lib/osmag_llm, or $OSMAG_LLM_BIN_DIR); the navfn
# comparison needs a ROS master: one is started (and stopped) when none runs.
set -euo pipefail
export PATH="/usr/bin:$PATH"   # ROS's python for roscore / rostopic
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
BIN="${OSMAG_LLM_BIN_DIR:-$ROOT/.ws/catkin/devel/lib/osmag_llm}"
ARGS=()
EXTRA=()
NAVFN=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --pairs|--resolution) ARGS+=("$1" "$2"); shift 2 ;;
    --bin) BIN="$2"; shift 2 ;;
    --no-navfn) NAVFN=0; shift ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    -*) echo "run_bench_planner: unknown option $1" >&2; exit 2 ;;
    *) [[ -f "$1" ]] || { echo "run_bench_planner: no such map $1" >&2; exit 2; }; EXTRA+=("$1"); shift ;;
  esac
done
if [[ ! -x "$BIN/osmag_bench_planner" ]]; then
  echo "run_bench_planner: $BIN/osmag_bench_planner is not built (make build)" >&2
  exit 2
fi
TMP="$(mktemp -d)"
CORE_PID=""
cleanup() { [[ -n "$CORE_PID" ]] && kill "$CORE_PID" 2>/dev/null; rm -rf "$TMP"; }
trap cleanup EXIT
SYNTH="$TMP/synthetic.osm"
if /usr/bin/python3 "$HERE/make_bench_map.py" "$SYNTH" --rooms 150 --levels 2 >&2 2>/dev/null; then
  echo "# synthetic building: make_bench_map.py --rooms 150 --levels 2" >&2
else
  /usr/bin/python3 "$HERE/make_bench_map.py" "$SYNTH" >&2
  echo "# synthetic map: make_bench_map.py (150 areas; --rooms not available)" >&2
fi
MAPS=("$ROOT/maps/demo_building.osm")
if [[ -d "$ROOT/../shared/maps" ]]; then
  for m in "$ROOT"/../shared/maps/*.osm; do MAPS+=("$m"); done
fi
MAPS+=("$SYNTH" "${EXTRA[@]+"${EXTRA[@]}"}")
echo "# osmag_bench_planner ($(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
"$BIN/osmag_bench_planner" "${ARGS[@]+"${ARGS[@]}"}" "${MAPS[@]}"
if [[ "$NAVFN" = 1 && -x "$BIN/osmag_bench_planner_navfn" ]]; then
  echo
  echo "# osmag_bench_planner_navfn (load $(cut -d' ' -f1-3 /proc/loadavg))"
  if ! rostopic list >/dev/null 2>&1; then
    roscore -p "${ROS_MASTER_PORT:-11411}" >/dev/null 2>&1 &
    CORE_PID=$!
    export ROS_MASTER_URI="http://localhost:${ROS_MASTER_PORT:-11411}"
    for _ in $(seq 50); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
  fi
  NAVFN_MAPS=("$ROOT/maps/demo_building.osm")
  SHT="$ROOT/../shared/maps/shanghaitech_d2_1_2F_3F.osm"
  [[ -f "$SHT" ]] && NAVFN_MAPS+=("$SHT")
  NAVFN_MAPS+=("$SYNTH" "${EXTRA[@]+"${EXTRA[@]}"}")
  "$BIN/osmag_bench_planner_navfn" "${ARGS[@]+"${ARGS[@]}"}" "${NAVFN_MAPS[@]}"
elif [[ "$NAVFN" = 1 ]]; then
  echo "# osmag_bench_planner_navfn not built (navfn / global_planner not found at configure time)"
fi
