#!/usr/bin/env bash
# Run every test suite of osmag_llm and print a summary; the last line of output is exactly
# "N passed, N failed, N skipped". Exit code 1 if anything failed or a suite crashed.
# Needs tools/setup.sh to have run (make test does both).
#   (a) pytest test/python           with .ws/venv   (ROS python, devel space sourced)
#   (b) pytest test/python -m "not ros" with .ws/venv38 (Python 3.8, PYTHONPATH=src, no ROS)
#   (c) catkin_make run_tests        gtests and rostests of CMakeLists.txt and cmake/*.cmake
#   (d) vermin -t=3.8-               src/ and scripts/ stay Python 3.8 compatible
# Environment: OSMAG_JOBS=2, OSMAG_PYTEST_ARGS="..." (extra pytest args, e.g. -k map),
#              OSMAG_SKIP_CATKIN_TESTS=1
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="$ROOT/.ws"
CATKIN_WS="$WS/catkin"
RESULTS="$WS/test_results"
JOBS="${OSMAG_JOBS:-2}"
export PATH="/usr/bin:$PATH"
export OPENBLAS_NUM_THREADS=1
export PYTHONDONTWRITEBYTECODE=1
export ROS_HOME="$WS/ros_home"   # rostest logs stay in the workspace

log() { echo "[test] $*"; }

if [ ! -x "$WS/venv/bin/python" ]; then
  echo "[test] ERROR: .ws/venv missing: run tools/setup.sh (or make test)" >&2
  echo "0 passed, 1 failed, 0 skipped"
  exit 1
fi
rm -rf "$RESULTS" "$CATKIN_WS/build/test_results"
mkdir -p "$RESULTS" "$WS/logs" "$ROS_HOME"
cd "$ROOT"

summary_args=()
read -r -a extra_pytest <<<"${OSMAG_PYTEST_ARGS:-}"

# A failed catkin_make (tools/setup.sh build) is one failed suite; the suites that can still
# run do.
build_rc="$(cat "$WS/logs/build_status" 2>/dev/null || echo 0)"
if [ "$build_rc" != 0 ]; then
  log "catkin_make FAILED (see .ws/logs/catkin_make.log): running what can run"
  summary_args+=(--check "catkin_make (build)" 1)
fi
have_devel=0
if [ -f "$CATKIN_WS/devel/setup.bash" ]; then
  have_devel=1
  if [ -f /opt/ros/noetic/setup.bash ]; then
    set +u; source /opt/ros/noetic/setup.bash; set -u
  fi
  set +u; source "$CATKIN_WS/devel/setup.bash"; set -u
fi

# (a) pytest, ROS python
if [ "$have_devel" = 0 ]; then
  log "pytest (ROS python): NOT RUN, no devel space .ws/catkin/devel"
  summary_args+=(--check "pytest (ROS python)" 1)
else
log "pytest test/python (ROS, $("$WS/venv/bin/python" --version 2>&1))"
# src/ goes AFTER the devel space: `import osmag_llm` must find the devel package (it holds the
# generated msg/srv modules and extends its __path__ to src/osmag_llm); a conftest that puts
# src/ first when it is missing from sys.path then leaves sys.path alone.
PYTHONPATH="${PYTHONPATH:+$PYTHONPATH:}$ROOT/src" \
"$WS/venv/bin/python" -m pytest -q -p no:cacheprovider --junitxml="$RESULTS/pytest-ros.xml" \
  "${extra_pytest[@]}" test/python
rc=$?
summary_args+=(--pytest "pytest (ROS python)" "$rc" "$RESULTS/pytest-ros.xml")
fi

# (b) pytest, Python 3.8 without ROS
if [ -x "$WS/venv38/bin/python" ]; then
  log "pytest test/python -m 'not ros' ($("$WS/venv38/bin/python" --version 2>&1), no ROS)"
  env -u PYTHONPATH -u ROS_PACKAGE_PATH -u CMAKE_PREFIX_PATH -u ROS_MASTER_URI \
    PYTHONPATH="$ROOT/src" "$WS/venv38/bin/python" -m pytest -q -p no:cacheprovider -m "not ros" \
    --junitxml="$RESULTS/pytest-py38.xml" "${extra_pytest[@]}" test/python
  rc=$?
  summary_args+=(--pytest "pytest (py3.8, no ROS)" "$rc" "$RESULTS/pytest-py38.xml")
else
  log "pytest under Python 3.8: SKIPPED (.ws/venv38 missing; see tools/setup.sh)"
  summary_args+=(--skip "pytest (py3.8, no ROS)" ".ws/venv38 missing")
fi

# (c) gtests + rostests
if [ "${OSMAG_SKIP_CATKIN_TESTS:-0}" = 1 ]; then
  summary_args+=(--skip "catkin run_tests" "OSMAG_SKIP_CATKIN_TESTS=1")
elif [ ! -f "$CATKIN_WS/build/Makefile" ]; then
  log "catkin run_tests: NOT RUN, no build space .ws/catkin/build"
  summary_args+=(--check "catkin run_tests" 1)
else
  log "catkin_make run_tests (gtest + rostest; log: .ws/logs/run_tests.log)"
  make -C "$CATKIN_WS/build" run_tests -j"$JOBS" \
    >"$WS/logs/run_tests.log" 2>&1
  rc=$?
  if [ "$rc" -ne 0 ]; then
    grep -n -E 'error|Error' "$WS/logs/run_tests.log" | head -n 30
    tail -n 20 "$WS/logs/run_tests.log"
  fi
  # the per-test lines of gtest / rostest, for the log reader
  grep -E '^\[ +(OK|FAILED) +\]|^\[osmag_llm\.rosunit-|RESULT: ' "$WS/logs/run_tests.log" \
    | sed -e 's/\x1b\[[0-9;]*m//g' -e 's/^/[test]   /' | head -n 400
  summary_args+=(--catkin "catkin run_tests" "$rc" "$CATKIN_WS/build/test_results")
fi

# (d) Python 3.8 compatibility of the shipped code
vermin_targets=()
for d in src scripts; do [ -d "$ROOT/$d" ] && vermin_targets+=("$d/"); done
if [ ${#vermin_targets[@]} -gt 0 ] && [ -x "$WS/venv/bin/vermin" ]; then
  log "vermin -t=3.8- --eval-annotations --violations ${vermin_targets[*]}"
  "$WS/venv/bin/vermin" -q -t=3.8- --eval-annotations --violations --no-tips "${vermin_targets[@]}" \
    >"$WS/logs/vermin.log" 2>&1
  rc=$?
  sed 's/^/[test]   vermin: /' "$WS/logs/vermin.log" | head -n 60
  summary_args+=(--check "vermin (Python 3.8)" "$rc")
elif [ ${#vermin_targets[@]} -gt 0 ]; then
  summary_args+=(--check "vermin (Python 3.8)" 127)
  log "vermin not installed in .ws/venv: run tools/setup.sh"
fi

exec /usr/bin/python3 "$ROOT/tools/summarize_results.py" "${summary_args[@]}"
