#!/usr/bin/env bash
# Set up everything osmag_llm needs to build and test, idempotently:
#   1. system packages: Debian 12 -> apt-get install the missing ones of tools/debian_packages.txt;
#      Ubuntu + /opt/ros/noetic -> rosdep install --from-paths . --ignore-src -y
#   2. venvs: .ws/venv (ROS python, system site packages) and .ws/venv38 (Python 3.8, ROS-free);
#      pip runs only when the requirements file changed
#   2b. hooks: every tools/setup.d/*.sh of the parts, in name order
#   3. catkin_make in .ws/catkin (src/osmag_llm -> the repository)
# Usage: tools/setup.sh [deps] [venv] [hooks] [build]    (no argument = all four)
# Environment: OSMAG_SKIP_APT=1, OSMAG_SKIP_VENV38=1, OSMAG_PY38=/path/to/python3.8,
#              OSMAG_JOBS=2, OSMAG_BUILD_TYPE=RelWithDebInfo, OSMAG_VERBOSE=1, OSMAG_CMAKE_ARGS="..."
set -euo pipefail

ROOT="$(cd "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")/.." && pwd)"
WS="$ROOT/.ws"
CATKIN_WS="$WS/catkin"
ROS_PY=/usr/bin/python3
export PATH="/usr/bin:$PATH"   # ROS tools and python first, not pyenv's
JOBS="${OSMAG_JOBS:-2}"
BUILD_TYPE="${OSMAG_BUILD_TYPE:-RelWithDebInfo}"

mkdir -p "$WS/logs"

log() { echo "[setup] $*"; }
die() { echo "[setup] ERROR: $*" >&2; exit 1; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

hash_of() { cat "$@" 2>/dev/null | sha256sum | cut -d' ' -f1; }

ensure_ws_dir() {
  mkdir -p "$CATKIN_WS/src" "$WS/logs"
  # .ws is inside the package: never let catkin / rospack crawl into it.
  [ -f "$WS/CATKIN_IGNORE" ] || touch "$WS/CATKIN_IGNORE"
  # The package in the workspace is a directory of links to every top-level entry of the repository but .ws and
  # .git. (A link to the whole repository contains .ws itself: rosrun's `find -L` then looped through it and offered
  # each node up to 9 times. Now it finds the devel relay and the source script, the pair it resolves itself.)
  local pkg="$CATKIN_WS/src/osmag_llm" e name
  if [ -L "$pkg" ]; then rm -f "$pkg"; fi
  mkdir -p "$pkg"
  for e in "$ROOT"/* "$ROOT"/.[!.]*; do
    [ -e "$e" ] || [ -L "$e" ] || continue
    name="$(basename "$e")"
    case "$name" in .ws|.git) continue ;; esac
    if [ "$(readlink "$pkg/$name" 2>/dev/null)" != "../../../../$name" ]; then
      rm -rf "${pkg:?}/$name"
      ln -s "../../../../$name" "$pkg/$name"
    fi
  done
  for e in "$pkg"/* "$pkg"/.[!.]*; do   # links whose entry left the repository
    if [ -L "$e" ] && [ ! -e "$e" ]; then rm -f "$e"; fi
  done
}

# ------------------------------------------------------------------ 1. system packages
step_deps() {
  if [ "${OSMAG_SKIP_APT:-0}" = 1 ]; then log "system packages: skipped (OSMAG_SKIP_APT=1)"; return; fi
  if [ -f /opt/ros/noetic/setup.bash ]; then
    set +u; source /opt/ros/noetic/setup.bash; set -u
    command -v rosdep >/dev/null || die "rosdep not found: apt-get install python3-rosdep"
    if [ ! -d /etc/ros/rosdep/sources.list.d ]; then
      log "rosdep init"; as_root rosdep init
    fi
    if [ ! -d "${HOME:-/root}/.ros/rosdep/sources.cache" ]; then log "rosdep update"; rosdep update; fi
    if rosdep check --from-paths "$ROOT" --ignore-src >/dev/null 2>&1; then
      log "system packages: all rosdep keys installed"
    else
      log "rosdep install --from-paths . --ignore-src -y"
      (cd "$ROOT" && rosdep install --from-paths . --ignore-src -y)
    fi
    return
  fi
  command -v dpkg-query >/dev/null \
    || die "neither /opt/ros/noetic nor dpkg found: install the packages of tools/debian_packages.txt by hand" \
           "(see docs/building.md)"
  local pkgs missing=()
  mapfile -t pkgs < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$ROOT/tools/debian_packages.txt" | grep -v '^$')
  local status
  for p in "${pkgs[@]}"; do
    status="$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)"
    [ "$status" = installed ] || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    log "system packages: all ${#pkgs[@]} of tools/debian_packages.txt installed"
    return
  fi
  # With Recommends, like the developers' machines (rosbash = rosrun, rosdep, ... are Recommends).
  log "apt-get install ${missing[*]}"
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" \
    >"$WS/logs/apt.log" 2>&1 || { tail -n 30 "$WS/logs/apt.log"; die "apt-get install failed (log: .ws/logs/apt.log)"; }
}

# ------------------------------------------------------------------ 2. venvs
# make_venv DIR PYTHON REQUIREMENTS [venv args...]
make_venv() {
  local dir="$1" py="$2" req="$3"; shift 3
  if [ ! -x "$dir/bin/python" ] || ! "$dir/bin/python" -c 'import sys' >/dev/null 2>&1; then
    log "creating venv ${dir#$ROOT/} ($("$py" --version 2>&1))"
    rm -rf "$dir"
    if ! "$py" -m venv "$@" "$dir" >"$WS/logs/venv-$(basename "$dir").log" 2>&1; then
      cat "$WS/logs/venv-$(basename "$dir").log" >&2
      rm -rf "$dir"
      return 2
    fi
  fi
  local want have
  want="$(hash_of "$req")-$("$dir/bin/python" -c 'import sys; print(sys.version.split()[0])')"
  have="$(cat "$dir/.osmag_requirements_stamp" 2>/dev/null || true)"
  if [ "$want" = "$have" ]; then
    log "venv ${dir#$ROOT/}: requirements up to date"
    return
  fi
  log "venv ${dir#$ROOT/}: pip install -r ${req#$ROOT/}"
  "$dir/bin/python" -m pip install -q --disable-pip-version-check -r "$req" \
    >"$WS/logs/pip-$(basename "$dir").log" 2>&1 \
    || { tail -n 30 "$WS/logs/pip-$(basename "$dir").log"
         die "pip install failed for ${dir#$ROOT/} (log: .ws/logs/pip-$(basename "$dir").log)"; }
  echo "$want" >"$dir/.osmag_requirements_stamp"
}

find_py38() {
  if [ -n "${OSMAG_PY38:-}" ]; then echo "$OSMAG_PY38"; return; fi
  local root
  root="$(pyenv root 2>/dev/null || echo "${HOME:-/root}/.pyenv")"
  local c
  for c in "$root/versions/3.8.18/bin/python" "$root"/versions/3.8.*/bin/python /usr/bin/python3.8; do
    if [ -x "$c" ]; then echo "$c"; return; fi
  done
}

step_venv() {
  mkdir -p "$WS/logs"
  [ -x "$ROS_PY" ] || die "$ROS_PY not found"
  make_venv "$WS/venv" "$ROS_PY" "$ROOT/tools/python_requirements.txt" --system-site-packages \
    || die "could not create .ws/venv with $ROS_PY (apt-get install python3-venv)"
  if [ "${OSMAG_SKIP_VENV38:-0}" = 1 ]; then log "venv .ws/venv38: skipped (OSMAG_SKIP_VENV38=1)"; return; fi
  local py38
  py38="$(find_py38)"
  if [ -z "$py38" ] || [ ! -x "$py38" ]; then
    log "venv .ws/venv38: SKIPPED, no Python 3.8 found (${py38:-pyenv 3.8.x or /usr/bin/python3.8}; set OSMAG_PY38=...)"
    rm -rf "$WS/venv38"
    return
  fi
  make_venv "$WS/venv38" "$py38" "$ROOT/tools/python38_requirements.txt" \
    || log "venv .ws/venv38: SKIPPED, $py38 could not make a venv (apt-get install python3-venv / python3.8-venv)"
}

# ------------------------------------------------------------------ 2b. setup.d hooks
# Extra set-up steps of the parts (e.g. assembling an offline model directory): every
# tools/setup.d/*.sh, in name order, run with bash after the venvs. Each must be idempotent,
# print its own "[setup] ..." lines and exit non-zero on failure.
step_hooks() {
  local hook
  for hook in "$ROOT"/tools/setup.d/*.sh; do
    [ -f "$hook" ] || continue
    OSMAG_ROOT="$ROOT" bash "$hook" || die "set-up step ${hook#$ROOT/} failed"
  done
}

# ------------------------------------------------------------------ 3. catkin_make
step_build() {
  ensure_ws_dir
  if [ -f /opt/ros/noetic/setup.bash ]; then
    set +u; source /opt/ros/noetic/setup.bash; set -u
  fi
  command -v catkin_make >/dev/null || die "catkin_make not found (run tools/setup.sh deps)"
  local args=(-DPYTHON_EXECUTABLE="$ROS_PY" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -j"$JOBS")
  # the map model's compiled module also for the Python 3.8 venv, so that its tests run it as the robot will
  if [ -x "$WS/venv38/bin/python" ]; then
    args+=(-DOSMAG_NATIVE_PYTHONS="$WS/venv38/bin/python")
  else
    args+=(-DOSMAG_NATIVE_PYTHONS=)
  fi
  # shellcheck disable=SC2206
  [ -n "${OSMAG_CMAKE_ARGS:-}" ] && args+=(${OSMAG_CMAKE_ARGS})
  # catkin_make re-runs CMake only when these arguments change; CMake re-runs by itself
  # when CMakeLists.txt, cmake/*.cmake or the msg/srv/action directories change.
  local logf="$WS/logs/catkin_make.log"
  # tools/run_tests.sh reports a failed build as a failed suite (make test runs it anyway)
  echo 1 >"$WS/logs/build_status"
  log "catkin_make in .ws/catkin (log: .ws/logs/catkin_make.log)"
  if [ "${OSMAG_VERBOSE:-0}" = 1 ]; then
    (cd "$CATKIN_WS" && catkin_make "${args[@]}") 2>&1 | tee "$logf" || die "catkin_make failed"
  else
    if ! (cd "$CATKIN_WS" && catkin_make "${args[@]}") >"$logf" 2>&1; then
      grep -n -E 'error|Error|ERROR' "$logf" | head -n 40 || true
      echo "----- last lines of .ws/logs/catkin_make.log -----"
      tail -n 15 "$logf"
      die "catkin_make failed"
    fi
    grep -E '^-- osmag_llm: ' "$logf" | sed 's/^-- /[setup]   /' | awk '!seen[$0]++' || true
  fi
  echo 0 >"$WS/logs/build_status"
  log "devel space ready: source .ws/catkin/devel/setup.bash"
}

steps=("$@")
[ ${#steps[@]} -eq 0 ] && steps=(deps venv hooks build)
for s in "${steps[@]}"; do
  case "$s" in
    deps) step_deps ;;
    venv) step_venv ;;
    hooks) step_hooks ;;
    build) step_build ;;
    *) die "unknown step '$s' (deps, venv, hooks, build)" ;;
  esac
done
