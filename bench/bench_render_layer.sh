#!/bin/bash
# OsmagLayer benchmark (needs the costmap_2d build, i.e. osmag_bench_render_layer): starts a private ROS master on a
# free port, runs osmag_bench_render_layer on the synthetic 150-area map, the demo map and every shared map, stops it.
#   bench/bench_render_layer.sh [BIN_DIR [LEVEL]]
#     BIN_DIR: default $OSMAG_LLM_BIN_DIR or .ws/catkin/devel/lib/osmag_llm
#     LEVEL: the --level of every map (default: each map's first level)
set -e
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
bin=${1:-${OSMAG_LLM_BIN_DIR:-$repo/.ws/catkin/devel/lib/osmag_llm}}
if [ ! -x "$bin/osmag_bench_render_layer" ]; then
  echo "not built: $bin/osmag_bench_render_layer (needs costmap_2d)"
  exit 1
fi
tmp=$(mktemp -d)
/usr/bin/python3 "$here/make_bench_map.py" "$tmp/bench150.osm" > /dev/null
port=$(( 20000 + RANDOM % 20000 ))
export ROS_MASTER_URI=http://localhost:$port ROS_HOME=$tmp
rosmaster --core -p $port > "$tmp/master.log" 2>&1 &
master=$!
trap 'kill $master 2>/dev/null; rm -rf "$tmp"' EXIT
sleep 2
level_args=()
[ -n "${2:-}" ] && level_args=(--level "$2")
"$bin/osmag_bench_render_layer" "${level_args[@]}" "$tmp/bench150.osm" "$repo/maps/demo_building.osm" \
  "$repo"/../shared/maps/*.osm
