#!/usr/bin/env bash
# The published baseline of docs/evaluation.md ("Published baseline"): benchmarks from the real ShanghaiTech map
# (../shared/maps, when present) and from a synthetic 150-room, 2-level building (bench/make_bench_map.py), one per
# seed of bench/benchmark_seeds.txt; retrieval per kind (osmag eval) and search SR/SPL/DIR per kind
# (scripts/eval_sim_search, with the baseline sweep); the demo map's numbers beside them; tables in OUT/tables.md.
#
#   bench/run_benchmark_baseline.sh OUT                 # all seeds (about 30-40 min on 2 shared cores)
#   SEEDS="11" JOBS=2 bench/run_benchmark_baseline.sh OUT
#
# Env: PY (python with the venv's packages; default .ws/venv/bin/python), JOBS (eval_sim_search --jobs, default 2),
# SEEDS (default: bench/benchmark_seeds.txt), OSMAG_PLAN (osmag_plan binary; default: the build's), MAPS
# ("real synth", default both), REAL_MAP (default ../shared/maps/shanghaitech_d2_1_2F_3F.osm), SEARCH_ARGS (extra
# eval_sim_search flags; default "--resolution 0.1": the planner's grid, 3.5x faster than 0.05 m on the synthetic
# building, path lengths within ~0.1 %). Not part of `make test`.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
OUT="${1:?usage: bench/run_benchmark_baseline.sh OUT}"
PY="${PY:-$ROOT/.ws/venv/bin/python}"
JOBS="${JOBS:-2}"
SEEDS="${SEEDS:-$(grep -v '^#' "$HERE/benchmark_seeds.txt" | tr '\n' ' ')}"
MAPS="${MAPS:-real synth}"
SEARCH_ARGS="${SEARCH_ARGS:---resolution 0.1}"
REAL="${REAL_MAP:-$ROOT/../shared/maps/shanghaitech_d2_1_2F_3F.osm}"
export OPENBLAS_NUM_THREADS=1
mkdir -p "$OUT/_bench"
log() { echo "[baseline $(date -u +%H:%M:%S)] $*" >&2; }

declare -A MAP
if [[ " $MAPS " == *" real "* ]]; then
  if [ -f "$REAL" ]; then MAP[shanghaitech]="$REAL"; else log "no $REAL: real-map benchmark skipped"; fi
fi
if [[ " $MAPS " == *" synth "* ]]; then
  /usr/bin/python3 "$HERE/make_bench_map.py" "$OUT/_bench/synth150.osm" --rooms 150 --levels 2 --seed 0 >&2
  MAP[synth150]="$OUT/_bench/synth150.osm"
fi

for name in $(printf '%s\n' "${!MAP[@]}" | sort); do
  for seed in $SEEDS; do
    b="$OUT/_bench/$name/seed$seed"
    r="$OUT/$name/seed$seed"
    mkdir -p "$r" "$(dirname "$b")"
    [ -e "$b/manifest.json" ] ||
      "$PY" "$ROOT/scripts/osmag" benchmark make "${MAP[$name]}" --seed "$seed" --out "$b" >&2
    log "$name seed $seed: retrieval"
    "$PY" "$ROOT/scripts/osmag" eval "$b/map.osm" "$b/queries.json" --json "$r/retrieval.json" -q >/dev/null
    log "$name seed $seed: search"
    nice "$PY" "$ROOT/scripts/eval_sim_search" --world "$b/world.yaml" --queries "$b/queries.json" $SEARCH_ARGS \
      --per-level-start --jobs "$JOBS" --json "$r/search.json" -q > "$r/search.txt"
    tail -n 1 "$r/search.txt" >&2
  done
done

log "demo map"
mkdir -p "$OUT/demo"
"$PY" "$ROOT/scripts/osmag" eval "$ROOT/maps/demo_building.osm" "$ROOT/maps/demo_building_queries.json" \
  --json "$OUT/demo/retrieval.json" -q >/dev/null
"$PY" "$ROOT/scripts/eval_sim_search" --json "$OUT/demo/search.json" -q > "$OUT/demo/search.txt"
"$PY" "$HERE/baseline_tables.py" "$OUT" > "$OUT/tables.md"
log "tables: $OUT/tables.md"
