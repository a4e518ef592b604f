#!/usr/bin/env bash
# Build (if needed) and run the libFuzzer target of the osmAG map parser (docs/cpp_map_model.md).
#   test/fuzz/run_map_fuzz.sh [SECONDS=60] [extra libFuzzer args...]
# Needs clang++ with libFuzzer (Debian: apt-get install clang-14 libclang-rt-14-dev).
# Seeds: the test vectors, the error vectors, the fuzz regressions, the demo map and ../shared/maps.
# Work dir: $OSMAG_FUZZ_DIR (default /tmp/osmag_fuzz): corpus/, artifacts/ (crash-*, timeout-*, leak-*).
# A crash found becomes a regression: copy it to test/data/fuzz_regressions/<name>.osm (the gtest and the
# agreement test load every file there).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SECS="${1:-60}"; [ $# -gt 0 ] && shift
WORK="${OSMAG_FUZZ_DIR:-/tmp/osmag_fuzz}"
CXX="${OSMAG_FUZZ_CLANG:-$(command -v clang++-14 || command -v clang++ || true)}"
[ -n "$CXX" ] || { echo "clang++ not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
BIN="${OSMAG_FUZZ_BIN:-}"
if [ -z "$BIN" ]; then
  for c in "$ROOT/.ws/catkin/devel/lib/osmag_llm/osmag_fuzz_parser" "$WORK/osmag_fuzz_parser"; do
    [ -x "$c" ] && BIN="$c" && break
  done
fi
SRCS=("$ROOT"/src/lib/map/*.cpp)
if [ -z "$BIN" ] || [ "$BIN" = "$WORK/osmag_fuzz_parser" ]; then
  BIN="$WORK/osmag_fuzz_parser"
  mkdir -p "$WORK"
  newest="$(ls -t "${SRCS[@]}" "$ROOT"/src/lib/map/*.h "$ROOT"/include/osmag_llm/map/*.h "$ROOT/test/fuzz/fuzz_map_parser.cpp" | head -1)"
  if [ ! -x "$BIN" ] || [ "$newest" -nt "$BIN" ]; then
    echo "[fuzz] building $BIN with $CXX"
    "$CXX" -std=c++14 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
      -I"$ROOT/include" -I"$ROOT/src/lib/map" "$ROOT/test/fuzz/fuzz_map_parser.cpp" "${SRCS[@]}" \
      -lGeographicLib -o "$BIN"
  fi
fi
mkdir -p "$WORK/corpus" "$WORK/seeds" "$WORK/artifacts"
for f in "$ROOT"/test/data/maps/*.osm "$ROOT"/test/data/errors/*.osm "$ROOT"/test/data/fuzz_regressions/*.osm \
         "$ROOT"/maps/demo_building.osm "$ROOT"/../shared/maps/*.osm; do
  [ -f "$f" ] && cp "$f" "$WORK/seeds/$(basename "$(dirname "$f")")_$(basename "$f")"
done
echo "[fuzz] $BIN for ${SECS}s (corpus $WORK/corpus, seeds $WORK/seeds, artifacts $WORK/artifacts)"
exec "$BIN" -max_total_time="$SECS" -max_len=262144 -timeout=10 -rss_limit_mb=2048 \
  -dict="$ROOT/test/fuzz/osmag.dict" -artifact_prefix="$WORK/artifacts/" -print_final_stats=1 "$@" \
  "$WORK/corpus" "$WORK/seeds"
