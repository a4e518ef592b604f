#!/usr/bin/env bash
# Benchmark the C++ map model on the shared real maps and the demo map (docs/cpp_map_model.md).
#   bench/run_bench_map_parse.sh [--repeat N] [extra.osm ...]
# The binary is looked for in $OSMAG_LLM_BIN_DIR, then .ws/catkin/devel/lib/osmag_llm (build it with make build).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN=""
for d in "${OSMAG_LLM_BIN_DIR:-}" "$ROOT/.ws/catkin/devel/lib/osmag_llm"; do
  if [ -n "$d" ] && [ -x "$d/osmag_bench_map_parse" ]; then BIN="$d/osmag_bench_map_parse"; break; fi
done
[ -n "$BIN" ] || { echo "osmag_bench_map_parse not built (make build, or set OSMAG_LLM_BIN_DIR)" >&2; exit 2; }
args=()
if [ "${1:-}" = "--repeat" ]; then args+=(--repeat "$2"); shift 2; fi
files=()
if [ -d "$ROOT/../shared/maps" ]; then
  for f in "$ROOT"/../shared/maps/*.osm; do files+=("$(cd "$(dirname "$f")" && pwd)/$(basename "$f")"); done
else
  echo "(../shared/maps absent: benchmarking the demo map only)" >&2
fi
[ -f "$ROOT/maps/demo_building.osm" ] && files+=("$ROOT/maps/demo_building.osm")
files+=("$@")
[ ${#files[@]} -gt 0 ] || { echo "no maps to benchmark" >&2; exit 2; }
echo "$(basename "$BIN"): $(uname -m), $(nproc) cores"
exec "$BIN" "${args[@]}" "${files[@]}"
