#!/bin/sh
# The retrieval evaluation of docs/evaluation.md on the demo map (offline backend); not part of `make test`.
# Usage: bench/eval_demo.sh [extra osmag eval args, e.g. --backend openai --model ...]
# Writes .ws/eval/demo_building.{md,json}.
set -e
cd "$(dirname "$0")/.."
PY=.ws/venv/bin/python
[ -x "$PY" ] || PY=python3
mkdir -p .ws/eval
OPENBLAS_NUM_THREADS=1 "$PY" scripts/osmag eval maps/demo_building.osm maps/demo_building_queries.json --k 1 2 3 \
    --json .ws/eval/demo_building.json --markdown .ws/eval/demo_building.md "$@"
