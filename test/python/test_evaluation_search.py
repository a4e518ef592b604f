"""The search evaluation: DIR and relocated scoring by hand, the query format's new fields, the evaluator's skip
reasons and episodes (fake straight-line planner), the pinned detector's views, and osmag_plan --batch (skipped
when osmag_plan is not built; $OSMAG_PLAN points at another build)."""
import json
import math
import os
import subprocess
from types import SimpleNamespace

import pytest

from conftest import DEMO_MAP, REPO
from osmag_llm.evaluation import metrics
from osmag_llm.evaluation.planner_client import BatchPlanner, PlannerError, find_planner
from osmag_llm.evaluation.queries import QueryFileError, parse_queries
from osmag_llm.evaluation.retrieval_eval import score_result, summarise

WORLD = os.path.join(REPO, "config", "sim", "worlds", "demo_building.yaml")


# ---- DIR and relocated scoring, by hand -----------------------------------------------------------------------
def test_dir_by_hand():
    inst = [(10.0, 10.0, "1")]
    near = [(10.5, 10.5, "1")]                       # 0.71 m: the answer points at the object
    far = [(12.0, 10.0, "1"), (10.0, 10.0, "2")]     # 2 m away, and the right place on the wrong level
    assert not metrics.nodes_miss_instances(near + far, inst)
    assert metrics.nodes_miss_instances(far, inst)
    assert not metrics.nodes_miss_instances([(11.0, 10.0, "1;2")], inst)      # exactly 1 m is not > 1 m
    six = far + [(50, 50, "1")] * 3 + [(10.2, 10.0, "1")]                   # a near node at rank 6 does not count
    assert metrics.nodes_miss_instances(six, inst)
    # four queries: (miss, found) -> two qualify, one of them found -> DIR 0.5
    recs = [(True, True), (True, False), (False, True), (False, False)]
    assert metrics.detection_improved_rate(recs) == pytest.approx(0.5)
    assert metrics.detection_improved_rate([(False, True)]) is None


def _node(room, level, kind, label, node_id):
    return SimpleNamespace(room_id="r_" + room + level, room_name=room, level=level, kind=kind, label=label,
                           node_id=node_id)


def _res(nodes):
    return SimpleNamespace(nodes=nodes, outcome=0, outcome_name="SUCCESS", message="", backend="offline",
                           fallback_used=False, latency_s=0.01)


def test_relocated_scoring_by_hand():
    q = parse_queries([{"query": "find the kettle", "kind": "relocated", "object": "kettle",
                        "rooms": [{"name": "pantry", "level": "1"}], "goals": ["ok1"], "stale": ["ok1"]}])[0]
    # the retriever trusts the map: the stale node in the kitchen first, the pantry third
    trusting = score_result(q, _res([_node("kitchen", "1", "object", "kettle", "ok1"),
                                     _node("lounge", "1", "object", "sofa", "os1"),
                                     _node("pantry", "1", "room", "pantry", "rp")]))
    assert trusting.rank == 3 and trusting.stale_hit is True and trusting.node_hit is None
    # the same room name on level 2 is not the pinned room
    wrong_level = score_result(q, _res([_node("pantry", "2", "room", "pantry", "rp2")]))
    assert wrong_level.rank is None and wrong_level.stale_hit is False
    right = score_result(q, _res([_node("pantry", "1", "room", "pantry", "rp")]))
    assert right.rank == 1
    s = summarise([trusting, wrong_level, right], [1, 3])["relocated"]
    assert s["first_room"] == pytest.approx(1 / 3.0) and s["success@3"] == pytest.approx(2 / 3.0)
    assert s["stale_hit"] == pytest.approx(1 / 3.0) and s["node_n"] == 0


@pytest.mark.parametrize("entry,needle", [
    ({"rooms": [{"name": "kitchen"}]}, "a room object is {\"name\": NAME, \"level\": LEVEL}"),
    ({"rooms": [{"name": "kitchen", "level": "1", "x": 1}]}, "a room object is"),
    ({"rooms": [{"name": "kitchen", "level": "1"}, {"name": "kitchen", "level": "1"}]}, "repeated room name"),
    ({"goals": "ok1"}, "field 'goals': must be a non-empty list of ids"),
    ({"goals": ["a", "a"]}, "field 'goals': repeated id"),
    ({"stale": ["ok1"]}, "field 'stale': only a 'relocated' query has stale nodes"),
])
def test_new_fields_errors(entry, needle):
    e = {"query": "kettle", "kind": "static", "object": "kettle", "rooms": ["kitchen"]}
    e.update(entry)
    with pytest.raises(QueryFileError) as ei:
        parse_queries([e], "q.json")
    assert str(ei.value).startswith("q.json: entry 0 ('kettle'): field") and needle in str(ei.value)


def test_pinned_room_and_old_files_round_trip():
    qs = parse_queries([{"query": "sink", "kind": "constrained", "object": "sink",
                         "rooms": ["kitchen", {"name": "restroom", "level": 2}], "level": "2"}])
    assert qs[0].room_specs == [("kitchen", None), ("restroom", "2")]
    assert qs[0].to_dict()["rooms"] == ["kitchen", {"name": "restroom", "level": "2"}]
    assert metrics.room_acceptable("restroom", "2", qs[0].room_specs)
    assert not metrics.room_acceptable("restroom", "1", qs[0].room_specs)
    assert metrics.room_acceptable("kitchen", "1;2", qs[0].room_specs, "2")


# ---- the evaluator with a fake planner -----------------------------------------------------------------------
class StraightPlanner(object):
    """Straight lines (None for every goal when ``reachable`` is False)."""

    def __init__(self, reachable=True):
        self.reachable, self.plan_ms, self.calls = reachable, 0.0, 0

    def lengths(self, level, start, goals):
        self.calls += 1
        return [math.hypot(g[0] - start[0], g[1] - start[1]) if self.reachable else None for g in goals]

    def path(self, level, start, goal):
        if not self.reachable:
            return None, []
        return math.hypot(goal[0] - start[0], goal[1] - start[1]), [start, goal]


def _retriever_base():
    from osmag_llm.executive.interfaces import Retriever
    return Retriever


class FirstNodeRetriever(_retriever_base()):
    """Answers one node: where the map has the object named like the query."""

    def __init__(self, osm_map):
        self.map = osm_map

    def retrieve(self, query, mode, timeout_s, should_stop):
        from osmag_llm.executive import types as t
        for sn in sorted(self.map.semantic_nodes.values(), key=lambda n: n.sid):
            if sn.kind == "object" and sn.label in query:
                room = self.map.areas[sn.room]
                return t.Answer([t.ResponseNode(room.sid, room.name, sn.level, sn.sid, "object", sn.label, sn.x,
                                                sn.y)])
        raise t.RetrievalError("NO_MATCH")


@pytest.fixture(scope="module")
def world():
    from osmag_llm.sim.world import load_world
    return load_world(WORLD)


def _evaluator(world, planner, **kw):
    from osmag_llm.evaluation.sim_search import Evaluator
    from osmag_llm.executive.search import ExecutiveConfig
    return Evaluator(world, planner, FirstNodeRetriever(world.osm_map), ExecutiveConfig(), **kw)


def test_skip_reasons(world):
    from osmag_llm.evaluation.sim_search import (SKIP_NO_GOAL, SKIP_OTHER_LEVEL, SKIP_UNAPPROACHABLE,
                                                 SKIP_UNREACHABLE, EpisodeSpec)
    on1 = [o for o in world.objects if o.level == "1" and o.source == "map"][0]
    on2 = [o for o in world.objects if o.level == "2"][0]
    ev = _evaluator(world, StraightPlanner())
    assert ev.run(EpisodeSpec("x", "find the unicorn", "unicorn", "static", ["nope"]))[0].skip == SKIP_NO_GOAL
    assert ev.run(EpisodeSpec("x", on2.label, on2.label, "static", [on2.id]))[0].skip == SKIP_OTHER_LEVEL
    up = _evaluator(world, StraightPlanner(), per_level_start=True).run(
        EpisodeSpec("x", on2.label, on2.label, "static", [on2.id]))
    assert not up[0].skip and up[0].start[2] == "2"              # --per-level-start: starts on level 2
    assert _evaluator(world, StraightPlanner(False)).run(
        EpisodeSpec("x", on1.label, on1.label, "static", [on1.id]))[0].skip == SKIP_UNREACHABLE
    ev2 = _evaluator(world, StraightPlanner())

    class NoPose(object):
        def approach(self, node, timeout_s=0.0):
            from osmag_llm.executive import types as t
            raise t.StepError("walled in")
    ev2.approacher = NoPose()
    assert ev2.run(EpisodeSpec("x", on1.label, on1.label, "static", [on1.id]))[0].skip == SKIP_UNAPPROACHABLE


def test_episode_executive_and_sweep(world):
    from osmag_llm.evaluation.sim_search import EpisodeSpec, summary
    mapped = [o for o in world.objects if o.level == "1" and o.source == "map" and o.label == "fridge"][0]
    ev = _evaluator(world, StraightPlanner())
    rs = ev.run(EpisodeSpec("fridge", "find the fridge", "fridge", "static", [mapped.id]))
    ex, sw = rs
    assert ex.method == "executive" and sw.method == "sweep"
    assert ex.found and ex.nodes_visited >= 1 and ex.shortest_m > 0
    assert ex.top_miss is False                                   # the answer's node is the fridge itself
    assert 0 < ex.episode().spl_term() <= 1.0
    assert sw.path_m >= sw.shortest_m * 0.5 and sw.nodes_visited >= 1
    s = summary(rs, "executive")
    assert s["all"]["n"] == 1 and s["static"]["sr"] == 1.0
    d = ex.to_dict()
    assert d["goals"] == [mapped.id] and "spl_term" in d and json.dumps(d)


def test_pinned_detector_views(world):
    from osmag_llm.evaluation.sim_detector import PinnedDetector, SimRobot
    o = [x for x in world.objects if x.level == "1" and x.source == "map"][0]
    r = SimRobot(o.x - 1.0, o.y, "1", yaw=math.pi)                # 1 m west of it, facing west (away)
    det = PinnedDetector(r, world, [o.id])
    assert det.seen(r.x, r.y, r.yaw, det.hfov / 2.0) is None      # the forward camera does not see behind
    assert det.seen(r.x, r.y, 0.0, det.hfov / 2.0) is o           # facing it
    r.yaw = math.pi / 2                                           # facing north: the head pan reaches east
    assert det.detect("x", None, 1.0, lambda: False).found
    far = SimRobot(o.x - 4.5, o.y, "1", yaw=0.0)
    assert not PinnedDetector(far, world, [o.id]).detect("x", None, 1.0, lambda: False).found   # > 4 m


# ---- osmag_plan --batch -----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def plan_binary():
    b = find_planner()
    if not b:
        pytest.skip("osmag_plan is not built (tools/setup.sh build) and $OSMAG_PLAN is not set")
    return b


def test_batch_planner(plan_binary):
    pl = BatchPlanner(plan_binary, DEMO_MAP)
    try:
        d = pl.lengths("1", (8.0, 10.0), [(20.0, 10.0), (500.0, 500.0), (8.0, 10.0)])
        assert d[0] == pytest.approx(12.0, abs=0.3) and d[1] is None and d[2] == 0.0
        length, pts = pl.path("1", (8.0, 10.0), (20.0, 10.0))
        assert length == pytest.approx(d[0]) and len(pts) > 10
        assert all(math.hypot(b[0] - a[0], b[1] - a[1]) <= 0.5 for a, b in zip(pts, pts[1:]))
        n = pl.requests
        pl.lengths("1", (8.0, 10.0), [(20.0, 10.0)])              # cached: no new request
        assert pl.requests == n
        with pytest.raises(PlannerError, match="no level '7'"):
            pl.lengths("7", (8.0, 10.0), [(20.0, 10.0)])
        assert pl.lengths("1", (8.0, 10.0), [(16.0, 10.0)])[0] > 0   # still alive after a bad request
    finally:
        pl.close()


def test_batch_many_goals_one_search_matches_astar(plan_binary):
    goals = [(20.0, 10.0), (16.75, 15.0), (500.0, 500.0), (12.0, 10.5), (8.0, 10.0)]
    pl = BatchPlanner(plan_binary, DEMO_MAP)
    try:
        many = pl.lengths("1", (8.0, 10.0), goals)             # >= 4 goals: one Dijkstra
        pl.cache.clear()
        one = [pl.lengths("1", (8.0, 10.0), [g])[0] for g in goals]   # one A* each
    finally:
        pl.close()
    assert many[2] is None and one[2] is None and many[4] == 0.0
    for a, b in zip(many, one):
        if a is not None:
            assert b is not None and abs(a - b) <= 0.02 * b + 0.05, (many, one)


def test_batch_planner_hierarchical(plan_binary):
    full, hier = BatchPlanner(plan_binary, DEMO_MAP), BatchPlanner(plan_binary, DEMO_MAP, hierarchical=True)
    try:
        a = full.lengths("1", (8.0, 10.0), [(20.0, 10.0), (16.75, 15.0)])
        b = hier.lengths("1", (8.0, 10.0), [(20.0, 10.0), (16.75, 15.0)])
        assert all(x is not None and y is not None and y >= x - 0.05 and y <= 1.2 * x + 0.5 for x, y in zip(a, b))
    finally:
        full.close()
        hier.close()


@pytest.mark.parametrize("flag,value", [("--robot-radius", "1e9"), ("--margin", "-1"), ("--resolution", "0"),
                                        ("--resolution", "nan"), ("--weight", "inf"), ("--cost-scale", "1e12")])
def test_plan_numeric_flags_one_line(plan_binary, flag, value):
    r = subprocess.run([plan_binary, DEMO_MAP, "--from", "8,10", "--to", "20,10", flag, value],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=30)
    assert r.returncode == 2 and r.stdout == ""
    assert len(r.stderr.strip().splitlines()) == 1 and flag in r.stderr, r.stderr


def test_eval_sim_search_missing_planner_is_one_line(tmp_path):
    py = os.path.join(REPO, ".ws", "venv", "bin", "python")
    if not os.path.exists(py):
        pytest.skip("no .ws/venv")
    r = subprocess.run([py, os.path.join(REPO, "scripts", "eval_sim_search"), "--planner-binary",
                        str(tmp_path / "none")], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=60)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "osmag_plan" in r.stderr


@pytest.mark.parametrize("args,needle", [(["--start", "1,2,9"], "--start '1,2,9': expected x,y,level with level"),
                                         (["--start-room", "nowhere@1"], "--start-room 'nowhere@1': no area"),
                                         (["--jobs", "0"], "--jobs must be in [1, 64]"),
                                         # outputs that cannot be written: refused before the run, not after it
                                         (["--json", "/tmp"], "/tmp: is a directory"),
                                         (["--markdown", "/proc/no/such/t.md"], "no directory /proc/no/such"),
                                         # an input is never an output (cli.outputs.refuse_inputs)
                                         (["--json", os.path.join(REPO, "maps", "demo_building_queries.json")],
                                          "is the query file (an input); refusing to overwrite it")])
def test_eval_sim_search_start_errors_are_one_line(plan_binary, args, needle):
    py = os.path.join(REPO, ".ws", "venv", "bin", "python")
    if not os.path.exists(py):
        pytest.skip("no .ws/venv")
    r = subprocess.run([py, os.path.join(REPO, "scripts", "eval_sim_search"), "--planner-binary", plan_binary,
                        "--limit", "1"] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=120, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
    assert r.returncode == 2 and needle in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
