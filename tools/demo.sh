#!/usr/bin/env bash
# The demo (`make demo`): the main job on embedded defaults, no network, no GPU, no robot.
# Runs each part that is built on the bundled semantic map maps/demo_building.osm and says what it shows.
# Step 6 (the simulated search, scripts/run_sim_demo) runs when osmag_navigator and osmag_map_server are built.
# Environment: OSMAG_DEMO_MAP (default maps/demo_building.osm), OSMAG_DEMO_QUERY (default "measuring cup"),
#              OSMAG_DEMO_OUT (default .ws/demo: where renders and plans are written).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
export PATH="/usr/bin:$PATH"
MAP="${OSMAG_DEMO_MAP:-maps/demo_building.osm}"
QUERY="${OSMAG_DEMO_QUERY:-measuring cup}"
OUT="${OSMAG_DEMO_OUT:-$ROOT/.ws/demo}"
mkdir -p "$OUT"
if [ -f .ws/catkin/devel/setup.bash ]; then
  set +u; source .ws/catkin/devel/setup.bash; set -u
fi
PY="$ROOT/.ws/venv/bin/python"
[ -x "$PY" ] || PY=/usr/bin/python3
export OPENBLAS_NUM_THREADS=1
osmag() { "$PY" "$ROOT/scripts/osmag" "$@"; }
step() { printf '\n=== %s\n' "$*"; }
# a C++ binary of this package is built (found as `osmag render` / `osmag plan` find it: osmag_llm.resources)
have_bin() {
  "$PY" -c 'import sys; sys.path.insert(0, "src"); from osmag_llm.resources import find_binary
sys.exit(0 if find_binary(sys.argv[1]) else 1)' "$1"
}

[ -f "$MAP" ] || { echo "demo: map $MAP not found" >&2; exit 1; }

step "1. the semantic-osmAG map: osmag info $MAP"
osmag info "$MAP"

step "2. what the LLM sees (simplified map, no coordinates): osmag strip $MAP | head -40"
osmag strip "$MAP" | head -40
echo "... ($(osmag strip "$MAP" | wc -l) lines)"

if osmag retrieve --help >/dev/null 2>&1; then
  step "3. retrieval (offline embedded retriever): osmag retrieve $MAP \"$QUERY\""
  osmag retrieve "$MAP" "$QUERY"
else
  step "3. retrieval: not available in this build (osmag retrieve)"
fi

levels=$(osmag info "$MAP" --json | "$PY" -c 'import json,sys; print(" ".join(json.load(sys.stdin)["levels"]))')
if have_bin osmag_render; then
  for lv in $levels; do
    step "4. occupancy grid of level $lv: osmag render $MAP --level $lv --resolution 0.05 --out $OUT/level_$lv"
    osmag render "$MAP" --level "$lv" --resolution 0.05 --out "$OUT/level_$lv"
  done
else
  step "4. rendering: osmag_render is not built in this checkout"
fi

if have_bin osmag_plan; then
  step "5. a room-to-room plan"
  "$PY" - "$MAP" <<'PYEOF' | while read -r lv a b; do
import sys
sys.path.insert(0, "src")
from osmag_llm.map import load_map
m = load_map(sys.argv[1])
lv = m.levels()[0]
rooms = [a for a in m.areas_on_level(lv) if not a.is_structure and len(a.levels) == 1]
rooms.sort(key=lambda a: a.polygon[0][0])
print(lv, rooms[0].sid, rooms[-1].sid)
PYEOF
    osmag plan "$MAP" --level "$lv" --from "$a" --to "$b" --hierarchical --png "$OUT/plan_$lv.png"
  done
else
  step "5. planning: osmag_plan is not built in this checkout"
fi

if have_bin osmag_navigator && have_bin osmag_map_server && [ -f .ws/catkin/devel/setup.bash ]; then
  step "6. the simulated search: scripts/run_sim_demo" \
    "(osmag_sim + map server + navigator + retrieval + detection + executive)"
  echo "   \"find the measuring cup\" was never mapped; the kettle moved from the kitchen to the pantry since mapping"
  "$PY" scripts/run_sim_demo
else
  missing=""
  have_bin osmag_map_server || missing="$missing osmag_map_server"
  have_bin osmag_navigator || missing="$missing osmag_navigator"
  [ -f .ws/catkin/devel/setup.bash ] || missing="$missing (the catkin devel space)"
  step "6. the simulated search: not run,$missing not built in this checkout" \
    "(scripts/run_sim_demo --navigator waypoints runs it with a stand-in move_base)"
fi

echo
echo "demo: done (outputs in ${OUT#$ROOT/})"
