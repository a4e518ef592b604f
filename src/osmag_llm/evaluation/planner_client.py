"""One ``osmag_plan --batch`` process per evaluation run (ROS-free): planned path lengths and paths on the rendered
grid, set up once per level, answers cached.

    pl = BatchPlanner(binary, "map.osm", hierarchical=False)
    pl.lengths("1", (8.0, 10.0), [(20.0, 10.0), (3.0, 4.0)])     # [12.0, None]  (None: no path)
    pl.path("1", (8.0, 10.0), (20.0, 10.0))                        # (12.0, [(x, y), ...]) or (None, [])
    pl.close()

The protocol (docs/evaluation.md, "Simulated search"): one JSON request per line on the planner's stdin,
``{"level": L, "from": [x, y], "to": [[x, y], ...], "path": bool}``, one answer line
``{"lengths": [...], "status": [...], "ms": t, "path": [...]}`` (-1 = no path) or ``{"error": ...}``.
"""
import json
import math
import os
import subprocess
import tempfile
from typing import Dict, List, Optional, Sequence, Tuple

Point = Tuple[float, float]
NEAR_M = 0.05


class PlannerError(RuntimeError):
    """The planner process failed (not built, died, answered an error)."""


def find_planner(explicit: str = "") -> Optional[str]:
    """``explicit``, else ``$OSMAG_PLAN``, else osmag_plan where the resource locator finds C++ binaries."""
    for cand in (explicit, os.environ.get("OSMAG_PLAN", "")):
        if cand:
            return cand if os.path.isfile(cand) and os.access(cand, os.X_OK) else None
    try:
        from ..resources import find_binary
        return find_binary("osmag_plan")
    except ImportError:
        return None


def _key(level: str, p: Point) -> Tuple[str, float, float]:
    return (level, round(p[0], 2), round(p[1], 2))


class BatchPlanner(object):
    def __init__(self, binary: str, map_path: str, hierarchical: bool = False, extra_args: Sequence[str] = ()):
        if not binary:
            raise PlannerError("osmag_plan is not built (tools/setup.sh build)")
        self.args = [binary, map_path, "--batch"] + (["--hierarchical"] if hierarchical else []) + list(extra_args)
        self._log = tempfile.TemporaryFile(mode="w+")       # set-up messages (never a pipe: it could fill up)
        try:
            self.proc = subprocess.Popen(self.args, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                         stderr=self._log, universal_newlines=True, bufsize=1)
        except OSError as e:
            raise PlannerError("cannot start %s: %s" % (binary, e.strerror or e))
        self.cache = {}   # type: Dict[tuple, Optional[float]]
        self.paths = {}   # type: Dict[tuple, Tuple[Optional[float], List[Point]]]
        self.requests = 0
        self.plan_ms = 0.0

    def _ask(self, req: dict) -> dict:
        try:
            self.proc.stdin.write(json.dumps(req) + "\n")
            self.proc.stdin.flush()
            line = self.proc.stdout.readline()
        except (OSError, ValueError) as e:
            raise PlannerError("osmag_plan died: %s%s" % (e, self._tail()))
        if not line:
            raise PlannerError("osmag_plan ended (exit %s)%s" % (self.proc.poll(), self._tail()))
        ans = json.loads(line)
        if "error" in ans:
            raise PlannerError("osmag_plan: %s" % ans["error"])
        self.requests += 1
        self.plan_ms += float(ans.get("ms", 0.0))
        return ans

    def _tail(self) -> str:
        try:
            self._log.seek(0)
            lines = self._log.read().strip().splitlines()
            return ": " + lines[-1] if lines else ""
        except (OSError, ValueError):
            return ""

    def lengths(self, level: str, start: Point, goals: Sequence[Point]) -> List[Optional[float]]:
        """Planned lengths from ``start`` to each goal on ``level`` (None = no path)."""
        out = [None] * len(goals)   # type: List[Optional[float]]
        todo = []
        for i, g in enumerate(goals):
            if math.hypot(g[0] - start[0], g[1] - start[1]) < NEAR_M:
                out[i] = 0.0
                continue
            k = _key(level, start) + _key(level, g)[1:]
            if k in self.cache:
                out[i] = self.cache[k]
            else:
                todo.append((i, k))
        if todo:
            ans = self._ask({"level": level, "from": [round(start[0], 3), round(start[1], 3)],
                             "to": [[round(goals[i][0], 3), round(goals[i][1], 3)] for i, _ in todo]})
            for (i, k), d in zip(todo, ans["lengths"]):
                self.cache[k] = None if d < 0 else float(d)
                out[i] = self.cache[k]
        return out

    def path(self, level: str, start: Point, goal: Point) -> Tuple[Optional[float], List[Point]]:
        """(length, points about 0.25 m apart) from ``start`` to ``goal``; (None, []) when there is no path."""
        if math.hypot(goal[0] - start[0], goal[1] - start[1]) < NEAR_M:
            return 0.0, [start]
        k = _key(level, start) + _key(level, goal)[1:]
        if k not in self.paths:
            ans = self._ask({"level": level, "from": [round(start[0], 3), round(start[1], 3)],
                             "to": [[round(goal[0], 3), round(goal[1], 3)]], "path": True})
            d = ans["lengths"][0]
            pts = [(float(p[0]), float(p[1])) for p in ans.get("path", [])]
            self.paths[k] = (None, []) if d < 0 else (float(d), pts)
            self.cache[k] = self.paths[k][0]
        return self.paths[k]

    def close(self) -> None:
        if self.proc.poll() is None:
            try:
                self.proc.stdin.close()
                self.proc.wait(timeout=10)
            except (OSError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()
        self._log.close()
