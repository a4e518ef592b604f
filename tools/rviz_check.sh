#!/usr/bin/env bash
# The opt-in rviz screenshot check (docs/monitoring.md; not part of `make test`): rviz under Xvfb with software GL,
# the simulated stack of launch/sim_demo.launch, the searches for the measuring cup and the kettle, screenshots at
# the start, mid-search and after each find in .ws/demo/rviz_*.png.  Needs: apt-get install rviz xvfb imagemagick
#   tools/rviz_check.sh [--out DIR] [--query TEXT ...]      (options of tools/rviz_check.py)
# Environment: OSMAG_RVIZ_SCREEN (default 1920x1200x24).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
export PATH="/usr/bin:$PATH"
missing=()
command -v rviz >/dev/null 2>&1 || [ -x /opt/ros/noetic/lib/rviz/rviz ] || missing+=(rviz)
command -v Xvfb >/dev/null 2>&1 || missing+=(xvfb)
command -v import >/dev/null 2>&1 || missing+=(imagemagick)
if [ ${#missing[@]} -gt 0 ]; then
  echo "rviz_check: missing ${missing[*]}: apt-get install ${missing[*]}" >&2
  exit 2
fi
if [ ! -f .ws/catkin/devel/setup.bash ]; then
  echo "rviz_check: no devel space: run make build first" >&2
  exit 2
fi
set +u; source .ws/catkin/devel/setup.bash; set -u
export OPENBLAS_NUM_THREADS=1 LIBGL_ALWAYS_SOFTWARE=1
# a free X display number
disp=99
while [ -e "/tmp/.X${disp}-lock" ] || [ -e "/tmp/.X11-unix/X${disp}" ]; do disp=$((disp + 1)); done
Xvfb ":$disp" -screen 0 "${OSMAG_RVIZ_SCREEN:-1920x1200x24}" -nolisten tcp >/dev/null 2>&1 &
xvfb_pid=$!
trap 'kill "$xvfb_pid" 2>/dev/null || true; wait "$xvfb_pid" 2>/dev/null || true' EXIT
for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X${disp}" ] && break; sleep 0.1; done
export DISPLAY=":$disp"
PY="$ROOT/.ws/venv/bin/python"
[ -x "$PY" ] || PY=/usr/bin/python3
"$PY" tools/rviz_check.py "$@"
