"""The simulated search evaluation (ROS-free): episodes of the real ``SearchExecutive`` with injected retriever,
navigator and detector, and the baseline sweep on the same episodes.  ``scripts/eval_sim_search`` is the CLI.

Per query: the goals (the query's ``goals`` world-object ids; without them, every world object whose label names
the object, for ``constrained`` queries also in its rooms and on its level), the start (:func:`choose_start`),
l_i = the planned path from the start to the approach pose of the nearest goal (``MapApproacher`` on its true
position), then one run of the executive and one of the sweep from the same start.  A query is **skipped** with one
reason: ``no goal in the world``, ``other level`` (no goal on the start level), ``unapproachable`` (no approach
pose for any goal on the level) or ``unreachable`` (no planned path to any of them).
"""
import inspect
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple

from ..executive.interfaces import Retriever as _ExecutiveRetriever
from . import metrics
from .baseline_sweep import run_sweep
from .sim_detector import PinnedDetector, SimRobot
from .sim_navigator import PlannedNavigator, PlannerPathLengths

SKIP_NO_GOAL = "no goal in the world"
SKIP_OTHER_LEVEL = "other level"
SKIP_UNAPPROACHABLE = "unapproachable"
SKIP_UNREACHABLE = "unreachable"


class EpisodeSpec(object):
    __slots__ = ("name", "query", "object", "kind", "goal_ids", "index")

    def __init__(self, name, query, object_name, kind, goal_ids, index=0):
        self.name, self.query, self.object, self.kind = name, query, object_name, kind
        self.goal_ids = list(goal_ids)
        self.index = index


class EpisodeResult(object):
    """One method's run of one episode (``method``: executive | sweep), or a skipped episode (``skip``)."""

    def __init__(self, spec: EpisodeSpec, method: str):
        self.spec, self.method = spec, method
        self.skip = ""
        self.found = False
        self.shortest_m = 0.0
        self.path_m = 0.0
        self.nodes_visited = 0
        self.rooms_visited = 0
        self.room_names = []   # type: List[str]   # the rooms searched (executive runs; by round)
        self.outcome = ""
        self.top_miss = None   # type: Optional[bool]   # DIR: the top-5 nodes all > 1 m from every goal
        self.on_the_way = False
        self.start = None      # type: Optional[Tuple[float, float, str]]
        self.seconds = 0.0
        self.planner_ms = 0.0  # planner time spent in this run (requests answered from the cache cost nothing)
        self.message = ""
        self.plot = None       # type: Optional[Dict[str, Any]]   # plots.search_record (eval_sim_search --png)

    def episode(self) -> metrics.Episode:
        return metrics.Episode(self.found, self.shortest_m, self.path_m, self.nodes_visited, self.spec.name)

    def to_dict(self) -> Dict[str, Any]:
        d = {"query": self.spec.query, "kind": self.spec.kind, "object": self.spec.object, "method": self.method,
             "goals": self.spec.goal_ids}
        if self.skip:
            d["skipped"] = self.skip
            return d
        d.update({"found": self.found, "l": round(self.shortest_m, 3), "p": round(self.path_m, 3),
                  "spl_term": round(self.episode().spl_term(), 4), "nodes_visited": self.nodes_visited,
                  "rooms_visited": self.rooms_visited, "outcome": self.outcome, "top5_miss": self.top_miss,
                  "on_the_way": self.on_the_way, "start": list(self.start) if self.start else None,
                  "seconds": round(self.seconds, 3), "planner_ms": round(self.planner_ms, 1),
                  "message": self.message})
        if self.room_names:
            d["rooms"] = self.room_names
        return d


def goal_ids_of(q, world) -> List[str]:
    """World-object ids that end the query's search (see the module docstring)."""
    if getattr(q, "goals", None):
        return [g for g in q.goals if world.find(g) is not None]
    rooms = q.room_specs if q.kind == "constrained" else None
    out = []
    for o in world.objects:
        if not metrics.label_matches(q.object, o.label):
            continue
        if rooms is not None and not metrics.room_acceptable(o.room, o.level, rooms, q.level):
            continue
        out.append(o.id)
    return out


def hub_start(world, level: str, approacher) -> Optional[Tuple[float, float, str]]:
    """A start on ``level``: a free point of the area with the most doors there (corridors first)."""
    from ..executive import types as t
    doors = {}  # type: Dict[str, int]
    for p in world.osm_map.passages.values():
        for a in (p.from_area, p.to_area):
            if a:
                doors[a] = doors.get(a, 0) + 1
    cands = [a for a in world.osm_map.areas.values() if level in a.levels and not a.is_structure
             and len(a.polygon) >= 3]
    cands.sort(key=lambda a: (-doors.get(a.id, 0), -a.area_m2, a.id))
    for a in cands[:5]:
        try:
            pose = approacher.approach(t.ResponseNode(a.sid, a.name, level, a.sid, "room", a.name, 0.0, 0.0))
        except t.StepError:
            continue
        return (pose.x, pose.y, level)
    return None


def choose_start(world, goals, default: Tuple[float, float, str], per_level: bool, approacher,
                 cache: Dict[str, Any]) -> Tuple[float, float, str]:
    """``default``; with ``per_level``, when no goal is on its level, the hub of the first goal's level."""
    if not per_level or any(o.level == default[2] for o in goals) or not goals:
        return default
    lv = sorted(set(o.level for o in goals))[0]
    if lv not in cache:
        cache[lv] = hub_start(world, lv, approacher)
    return cache[lv] or default


def shortest(world, approacher, planner, goals, start) -> Tuple[Optional[float], str]:
    """(l_i, '') or (None, skip reason)."""
    from ..executive import types as t
    on_level = [o for o in goals if o.level == start[2]]
    if not goals:
        return None, SKIP_NO_GOAL
    if not on_level:
        return None, SKIP_OTHER_LEVEL
    poses = []
    for o in on_level:
        node = t.ResponseNode("", o.room, o.level, "", "object", o.label, o.x, o.y, o.z)
        try:
            p = approacher.approach(node)
        except t.StepError:
            continue
        poses.append((p.x, p.y))
    if not poses:
        return None, SKIP_UNAPPROACHABLE
    ds = [d for d in planner.lengths(start[2], (start[0], start[1]), poses) if d is not None]
    if not ds:
        return None, SKIP_UNREACHABLE
    return min(ds), ""


class OfflineRetriever(_ExecutiveRetriever):
    """The executive's Retriever on an in-process retrieval.Retriever (when executive.local is not there)."""

    def __init__(self, rt):
        self.rt = rt

    def retrieve(self, query, mode, timeout_s, should_stop):
        from ..executive import types as t
        res = self.rt.retrieve(query)
        if not res.ok:
            raise t.RetrievalError('%s: %s' % (res.outcome_name, res.message))
        nodes = [t.ResponseNode(n.room_id, n.room_name, n.level, n.node_id, n.kind, n.label, n.x, n.y, n.z, n.rank)
                 for n in res.nodes]
        return t.Answer(nodes, True, res.message, res.backend, res.fallback_used)


def executive_retriever(rt, osm_map):
    try:
        from ..executive.local import LocalRetriever
    except ImportError:
        return OfflineRetriever(rt)
    return LocalRetriever(rt, osm_map)


class Evaluator(object):
    """Everything one worker needs: the world, the planner process, the retriever, the executive's config."""

    def __init__(self, world, planner, retriever, exec_config=None, range_m: float = 4.0,
                 start: Optional[Tuple[float, float, str]] = None, per_level_start: bool = False,
                 sweep: bool = True):
        from ..executive.approach import MapApproacher
        self.world, self.planner, self.retriever = world, planner, retriever
        self.cfg = exec_config
        self.range_m = float(range_m)
        self.approacher = MapApproacher(world.osm_map)
        s = world.start
        self.start = start or (s.x, s.y, s.level or world.levels()[0])
        self.per_level_start = per_level_start
        self.sweep = sweep
        self._hubs = {}   # type: Dict[str, Any]

    def _executive(self, robot, nav, det):
        from ..executive.search import ExecutiveConfig, SearchExecutive
        kw = {"odometer": lambda: robot.odo, "current_level": lambda: robot.level}
        params = inspect.signature(SearchExecutive.__init__).parameters
        if "path_lengths" in params:
            kw["path_lengths"] = PlannerPathLengths(self.planner, robot)
        return SearchExecutive(self.retriever, self.approacher, nav, det, self.cfg or ExecutiveConfig(), **kw)

    def run(self, spec: EpisodeSpec) -> List[EpisodeResult]:
        """[executive result] (+ [sweep result]); a skipped episode gives one result with ``skip`` set."""
        goals = [self.world.find(g) for g in spec.goal_ids]
        goals = [o for o in goals if o is not None]
        start = choose_start(self.world, goals, self.start, self.per_level_start, self.approacher, self._hubs)
        l_i, why = shortest(self.world, self.approacher, self.planner, goals, start)
        if l_i is None:
            r = EpisodeResult(spec, "executive")
            r.skip = why
            return [r]
        out = [self._run_executive(spec, start, l_i, goals)]
        if self.sweep:
            out.append(self._run_sweep(spec, start, l_i, out[0].top_miss))
        return out

    def _run_executive(self, spec, start, l_i, goals) -> EpisodeResult:
        t0, ms0 = time.time(), self.planner.plan_ms
        robot = SimRobot(start[0], start[1], start[2], self.world.start.yaw)
        det = PinnedDetector(robot, self.world, spec.goal_ids, self.range_m)
        nav = PlannedNavigator(robot, self.planner, det)
        res = self._executive(robot, nav, det).run(spec.query, object_name=spec.object)
        r = EpisodeResult(spec, "executive")
        r.found, r.shortest_m, r.path_m = bool(res.found), l_i, float(res.path_length_m)
        r.nodes_visited = int(res.nodes_visited)
        visited = [v.node for v in res.visits if v.status not in ("pending", "skipped_other_level")]
        r.rooms_visited = int(getattr(res, "rooms_visited", 0) or len(set(n.room_id for n in visited)))
        r.room_names = list(dict.fromkeys(n.room_name for n in visited))
        r.outcome = res.outcome_name
        r.on_the_way = bool(getattr(res, "found_on_the_way", False))
        answer = res.answer.nodes if res.answer is not None else []
        top = [(n.x, n.y, n.level) for n in answer[:metrics.DIR_TOP_K]]
        r.top_miss = metrics.nodes_miss_instances(top, [(o.x, o.y, o.level) for o in goals]) if top else True
        r.start, r.seconds, r.message = start, time.time() - t0, res.message
        r.planner_ms = self.planner.plan_ms - ms0
        from .plots import search_record
        r.plot = search_record(spec.name, spec.query, start, nav.trace, res, [(o.x, o.y) for o in goals], start[2])
        return r

    def _run_sweep(self, spec, start, l_i, top_miss) -> EpisodeResult:
        t0, ms0 = time.time(), self.planner.plan_ms
        robot = SimRobot(start[0], start[1], start[2], self.world.start.yaw)
        det = PinnedDetector(robot, self.world, spec.goal_ids, self.range_m)
        nav = PlannedNavigator(robot, self.planner, det)
        from ..executive.search import ExecutiveConfig
        budget = int(getattr(self.cfg or ExecutiveConfig(), "budget_rooms", 12))   # 12: executives before budgets
        found, visited, on_way, msg = run_sweep(self.world, self.approacher, nav, det, robot, spec.query,
                                                spec.object, budget)
        r = EpisodeResult(spec, "sweep")
        r.found, r.shortest_m, r.path_m = found, l_i, robot.odo
        r.nodes_visited = r.rooms_visited = visited
        r.outcome = "SUCCESS" if found else "NOT_FOUND"
        r.on_the_way, r.top_miss, r.start, r.message = on_way, top_miss, start, msg
        r.seconds = time.time() - t0
        r.planner_ms = self.planner.plan_ms - ms0
        return r


def specs_from_queries(queries: Sequence, world) -> List[EpisodeSpec]:
    """One episode per query; kind ``constrained_floor`` for a constrained query with a level (o, r, f)."""
    return [EpisodeSpec(q.query, q.query, q.object, q.kind + ("_floor" if q.kind == "constrained" and q.level else ""),
                        goal_ids_of(q, world), i) for i, q in enumerate(queries)]


def summary(results: Sequence[EpisodeResult], method: str) -> Dict[str, Dict[str, Any]]:
    """Per kind (and ``all``): n, SR, SPL, mean l / p, nodes visited, DIR (+ dir_n, the queries it applies to),
    found on the way."""
    rs = [r for r in results if r.method == method and not r.skip]
    kinds = []
    for r in rs:
        k = _group(r)
        if k not in kinds:
            kinds.append(k)
    out = {}
    for k in kinds + ["all"]:
        g = [r for r in rs if k == "all" or _group(r) == k]
        if not g:
            continue
        eps = [r.episode() for r in g]
        recs = [(bool(r.top_miss), r.found) for r in g]
        out[k] = {"n": len(g), "sr": metrics.success_rate(eps), "spl": metrics.spl(eps),
                  "l_mean": sum(e.shortest_m for e in eps) / len(eps), "p_mean": sum(e.path_m for e in eps) / len(eps),
                  "nodes_visited": metrics.nodes_visited_mean(eps),
                  "dir": metrics.detection_improved_rate(recs), "dir_n": sum(1 for m, _ in recs if m),
                  "on_the_way": sum(1 for r in g if r.on_the_way)}
    return out


def _group(r: EpisodeResult) -> str:
    return r.spec.kind


def skipped(results: Sequence[EpisodeResult]) -> Dict[str, int]:
    out = {}  # type: Dict[str, int]
    for r in results:
        if r.skip:
            out[r.skip] = out.get(r.skip, 0) + 1
    return dict(sorted(out.items()))
