"""The search executive's state machine with fake steps (order of nodes, stop at the first found, unreachable nodes
skipped, preemption at every step, not found after all nodes, levels, revisits, timeouts), look hints, the object
name of a query, the map-based fallback approach poses, and the config / action contracts.  ROS-free."""
import math
import os
import re
import threading

import pytest
import yaml

from osmag_llm.executive import (Answer, DetectResult, ExecutiveConfig, MapApproacher, NavResult, Pose2D,
                                 ResponseNode, RetrievalError, SearchExecutive, StepError, look_hint,
                                 object_of_query)
from osmag_llm.executive import types as t
from osmag_llm.executive.interfaces import Approacher, Detector, Navigator, Retriever
from osmag_llm.map import load_map

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def node(i, kind='object', room='kitchen', level='1', x=None, y=None):
    return ResponseNode('r_' + room, room, level, 'n%d' % i, kind, 'thing %d' % i, float(i if x is None else x),
                        float(0 if y is None else y), 0.8, i)


class Clock(object):
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


class FakeRetriever(Retriever):
    def __init__(self, nodes=None, error=None):
        self.nodes, self.error, self.calls = nodes or [], error, []

    def retrieve(self, query, mode, timeout_s, should_stop):
        self.calls.append((query, mode, timeout_s))
        if self.error is not None:
            raise self.error
        return Answer(list(self.nodes), True, 'fake', 'fake')


class FakeApproacher(Approacher):
    def __init__(self, fail=()):
        self.fail, self.calls = set(fail), []

    def approach(self, n, timeout_s):
        self.calls.append(n.node_id)
        if n.node_id in self.fail:
            raise StepError('no free cell near %s' % n.node_id)
        return Pose2D(n.x - 1.0, n.y, 0.0, 'osmag', 'fake')


class World(object):
    """Where the fake robot is, and how far it drove."""
    def __init__(self, clock):
        self.at, self.odo, self.clock = None, 0.0, clock


class FakeNavigator(Navigator):
    def __init__(self, world, fail=(), seconds=10.0, block_at=None, stop_event=None):
        self.world, self.fail, self.seconds = world, set(fail), seconds
        self.block_at, self.stop_event = block_at, stop_event
        self.goals = []

    def navigate(self, pose, timeout_s, should_stop):
        self.goals.append((pose.x, pose.y))
        key = round(pose.x + 1.0)
        if self.block_at is not None and key == self.block_at:
            self.stop_event.set()                    # "the user cancels now"
            for _ in range(1000):
                if should_stop():
                    raise t.Preempted('fake navigation cancelled')
            raise AssertionError('should_stop never turned true')
        self.world.clock.now += self.seconds
        if key in self.fail:
            return NavResult(False, 'no path to (%.1f, %.1f)' % (pose.x, pose.y))
        if self.world.at is not None:
            self.world.odo += math.hypot(pose.x - self.world.at[0], pose.y - self.world.at[1])
        self.world.at = (pose.x, pose.y)
        return NavResult(True, 'arrived')


class FakeDetector(Detector):
    def __init__(self, world, found_at=(), errors=(), seconds=5.0, block_at=None, stop_event=None):
        self.world, self.found_at, self.errors, self.seconds = world, set(found_at), set(errors), seconds
        self.block_at, self.stop_event = block_at, stop_event
        self.calls = []

    def detect(self, object_name, hint, timeout_s, should_stop):
        at = round(self.world.at[0] + 1.0)
        self.calls.append((object_name, hint, at))
        if self.block_at is not None and at == self.block_at:
            self.stop_event.set()
            for _ in range(1000):
                if should_stop():
                    return DetectResult(False, False, 'PREEMPTED', 'preempted')
            raise AssertionError('should_stop never turned true')
        self.world.clock.now += self.seconds
        if at in self.errors:
            return DetectResult(False, False, 'CAMERA_TIMEOUT', 'no frames')
        if at in self.found_at:
            return DetectResult(True, True, 'SUCCESS', 'found', (at + 0.1, 0.2, 0.8), 'map', 1.0, 2)
        return DetectResult(False, True, 'NOT_FOUND', 'not found in 5 views', views_checked=5)


def make(nodes, nav_fail=(), found_at=(), det_errors=(), approach_fail=(), cfg=None, level='1', retriever=None,
         nav_block=None, det_block=None):
    clock = Clock()
    world = World(clock)
    stop = threading.Event()
    progress = []
    ex = SearchExecutive(retriever or FakeRetriever(nodes), FakeApproacher(approach_fail),
                         FakeNavigator(world, nav_fail, block_at=nav_block, stop_event=stop),
                         FakeDetector(world, found_at, det_errors, block_at=det_block, stop_event=stop),
                         cfg or ExecutiveConfig(), odometer=lambda: world.odo, current_level=lambda: level,
                         clock=clock, on_progress=lambda s, i, r: progress.append((s, i)))
    return ex, world, stop, progress


# ------------------------------------------------------------------------------------------------ the search
def test_nodes_in_order_and_stop_at_the_first_found():
    nodes = [node(1), node(2), node(3, room='pantry'), node(4, room='pantry')]
    ex, world, stop, progress = make(nodes, found_at=[3])
    res = ex.run('find the measuring cup', should_stop=stop.is_set)
    assert res.found and res.outcome == t.SUCCESS and res.outcome_name == 'SUCCESS'
    assert res.node.node_id == 'n3' and res.object_name == 'measuring cup'
    assert ex.navigator.goals == [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]          # in order, and not node 4
    assert [v.status for v in res.visits] == [t.SEARCHED, t.SEARCHED, t.FOUND, t.PENDING]
    assert res.nodes_visited == 3
    assert res.detection.position == (3.1, 0.2, 0.8)
    assert res.path_length_m == pytest.approx(2.0)
    assert res.elapsed_s == pytest.approx(3 * 10.0 + 3 * 5.0)
    assert 'found measuring cup at (3.10, 0.20, 0.80) in map' in res.message and '#3 n3' in res.message
    states = [s for s, _ in progress]
    assert states[0] == t.RETRIEVING and states[-1] == t.DONE
    assert [(s, i) for s, i in progress if s == t.DETECTING] == [(t.DETECTING, 0), (t.DETECTING, 1),
                                                                 (t.DETECTING, 2)]
    assert ex.retriever.calls[0][:2] == ('find the measuring cup', '')


def test_unreachable_nodes_are_skipped():
    ex, world, stop, _ = make([node(1), node(2), node(3)], nav_fail=[1, 2], found_at=[3])
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.found and res.node.node_id == 'n3'
    assert [v.status for v in res.visits] == [t.NAV_FAILED, t.NAV_FAILED, t.FOUND]
    assert 'no path' in res.visits[0].message
    assert res.nodes_visited == 1
    assert [c[2] for c in ex.detector.calls] == [3]                 # never detects where it did not arrive


def test_no_approach_pose_is_skipped():
    ex, world, stop, _ = make([node(1), node(2)], approach_fail=['n1'], found_at=[2])
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.found and res.visits[0].status == t.APPROACH_FAILED
    assert 'no free cell' in res.visits[0].message


def test_all_unreachable_is_navigation_failed():
    ex, world, stop, _ = make([node(1), node(2)], nav_fail=[1, 2])
    res = ex.run('cup', should_stop=stop.is_set)
    assert not res.found and res.outcome == t.NAVIGATION_FAILED
    assert 'no response node could be reached' in res.message and res.nodes_visited == 0


def test_not_found_after_all_nodes():
    nodes = [node(i) for i in range(1, 7)]
    ex, world, stop, _ = make(nodes, nav_fail=[4])
    res = ex.run('cup', should_stop=stop.is_set)
    assert not res.found and res.outcome == t.NOT_FOUND
    assert res.nodes_visited == 5 and len(ex.detector.calls) == 5
    assert 'not found at 5 searched node(s) of 6' in res.message and '1 navigation_failed' in res.message
    assert res.node is None and res.detection is None


def test_detection_errors():
    ex, world, stop, _ = make([node(1), node(2)], det_errors=[1, 2])
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.DETECTION_FAILED and 'CAMERA_TIMEOUT' in res.message
    # an error at one node, a full search at the other: NOT_FOUND
    ex, world, stop, _ = make([node(1), node(2)], det_errors=[1])
    assert ex.run('cup', should_stop=stop.is_set).outcome == t.NOT_FOUND
    # an error at one node does not stop the search
    ex, world, stop, _ = make([node(1), node(2)], det_errors=[1], found_at=[2])
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.found and [v.status for v in res.visits] == [t.DETECT_FAILED, t.FOUND]


def test_preempted_while_navigating():
    ex, world, stop, _ = make([node(1), node(2), node(3)], nav_block=2, found_at=[3])
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.PREEMPTED and not res.found
    assert [v.status for v in res.visits] == [t.SEARCHED, t.INTERRUPTED, t.PENDING]
    assert len(ex.detector.calls) == 1


def test_preempted_while_detecting():
    ex, world, stop, _ = make([node(1), node(2)], det_block=1, found_at=[2])
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.PREEMPTED and res.visits[0].status == t.INTERRUPTED
    assert len(ex.navigator.goals) == 1


def test_preempted_before_anything_and_during_retrieval():
    ex, world, stop, _ = make([node(1)])
    stop.set()
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.PREEMPTED and ex.retriever.calls == []

    class SlowRetriever(Retriever):
        def retrieve(self, query, mode, timeout_s, should_stop):
            stop2.set()
            assert should_stop()
            raise t.Preempted('during retrieval')
    stop2 = threading.Event()
    ex, world, _, _ = make([], retriever=SlowRetriever())
    res = ex.run('cup', should_stop=stop2.is_set)
    assert res.outcome == t.PREEMPTED and 'retrieval' in res.message


def test_between_steps_preemption_is_seen():
    """A cancel that arrives while a step finishes successfully stops before the next step."""
    ex, world, stop, _ = make([node(1), node(2)])
    orig = ex.navigator.navigate

    def navigate(pose, timeout_s, should_stop):
        r = orig(pose, timeout_s, should_stop)
        stop.set()
        return r
    ex.navigator.navigate = navigate
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.PREEMPTED and ex.detector.calls == []


def test_total_timeout():
    cfg = ExecutiveConfig(total_timeout_s=32.0)
    ex, world, stop, _ = make([node(i) for i in range(1, 5)], cfg=cfg)
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.TIMEOUT and 'total_timeout_s 32' in res.message
    assert len(ex.navigator.goals) == 3                # 15 s per node: the fourth starts after 45 s > 32 s
    # the goal's own timeout is named as such, and a small one is not rounded to "0 s"
    ex, world, stop, _ = make([node(i) for i in range(1, 5)], cfg=cfg)
    res = ex.run('cup', should_stop=stop.is_set, timeout_s=0.25)
    assert res.outcome == t.TIMEOUT and "longer than the goal's timeout_s 0.25 s" in res.message, res.message


def test_retrieval_failures_and_bad_queries():
    ex, _, stop, _ = make([], retriever=FakeRetriever(error=RetrievalError('service down')))
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.RETRIEVAL_FAILED and 'service down' in res.message
    ex, _, stop, _ = make([], retriever=FakeRetriever(error=t.BadQuery('query too long')))
    assert ex.run('cup', should_stop=stop.is_set).outcome == t.BAD_QUERY
    ex, _, stop, _ = make([])
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.RETRIEVAL_FAILED and 'no node' in res.message
    assert ex.run('   ', should_stop=stop.is_set).outcome == t.BAD_QUERY


def test_other_levels_are_skipped():
    nodes = [node(1, level='2'), node(2, level='1;2'), node(3, level='1')]
    ex, _, stop, _ = make(nodes, found_at=[3])
    res = ex.run('cup', should_stop=stop.is_set)
    assert [v.status for v in res.visits] == [t.SKIPPED_LEVEL, t.SEARCHED, t.FOUND]
    assert 'on level 2, the robot is on level 1' in res.visits[0].message
    ex, _, stop, _ = make([node(1, level='2'), node(2, level='2')])
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.OTHER_LEVEL and ex.navigator.goals == []
    # unknown current level: every node is tried; skipping off, but a navigator that cannot change level:
    # skipped, named (never driven to on this level's grid)
    ex, _, stop, _ = make([node(1, level='2')], level='', found_at=[1])
    assert ex.run('cup', should_stop=stop.is_set).found
    ex, _, stop, _ = make([node(1, level='2')], cfg=ExecutiveConfig(skip_other_levels=False), found_at=[1])
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.OTHER_LEVEL and ex.navigator.goals == []
    assert 'cannot change level' in res.visits[0].message


def test_revisits_are_skipped_and_max_nodes():
    nodes = [node(1, x=5.0), node(2, x=5.1), node(3, x=9.0)]
    ex, _, stop, _ = make(nodes, found_at=[10])
    res = ex.run('cup', should_stop=stop.is_set)
    assert [v.status for v in res.visits] == [t.SEARCHED, t.SKIPPED_REVISIT, t.SEARCHED]
    assert len(ex.navigator.goals) == 2
    ex, _, stop, _ = make([node(i) for i in range(1, 6)], cfg=ExecutiveConfig(max_nodes=2))
    res = ex.run('cup', should_stop=stop.is_set)
    assert len(res.visits) == 2 and len(ex.navigator.goals) == 2


def test_object_name_override_and_internal_errors():
    ex, _, stop, _ = make([node(1)], found_at=[1])
    res = ex.run('something for breakfast', object_name='cereal box', should_stop=stop.is_set)
    assert ex.detector.calls[0][0] == 'cereal box' and res.object_name == 'cereal box'

    class Broken(Approacher):
        def approach(self, n, timeout_s):
            raise KeyError('bug')
    ex, _, stop, _ = make([node(1)])
    ex.approacher = Broken()
    res = ex.run('cup', should_stop=stop.is_set)
    assert res.outcome == t.INTERNAL_ERROR and 'KeyError' in res.message


def test_look_hints():
    cfg = ExecutiveConfig()
    pose = Pose2D(2.0, 3.0, math.pi / 2, 'osmag')
    obj = node(1)
    assert look_hint(obj, pose, cfg) == ('osmag', (1.0, 0.0, 0.8))
    vp = node(2, kind='viewpoint')
    frame, (x, y, z) = look_hint(vp, pose, cfg)
    assert frame == 'osmag' and (x, y, z) == pytest.approx((2.0, 4.5, 0.75))
    assert look_hint(node(3, kind='room'), pose, cfg) is None
    assert look_hint(obj, pose, ExecutiveConfig(object_look_hint=False)) is None


@pytest.mark.parametrize('query, rooms, expected', [
    ('find the measuring cup', ['kitchen', 'pantry'], 'measuring cup'),
    ('pillow in the living room', ['living room'], 'pillow'),
    ('where is the kettle in the kitchen?', ['kitchen'], 'kettle'),
    ('find the pillow in the lounge on floor 1', ['lounge'], 'pillow'),
    ('laptop on floor 2', ['office 203'], 'laptop'),
    ('cup of coffee', ['kitchen'], 'cup of coffee'),
    ('bring me a glass of water', ['kitchen'], 'glass of water'),
])
def test_object_of_query(query, rooms, expected):
    assert object_of_query(query, rooms) == expected


# ------------------------------------------------------------------------------------------------ approach poses
@pytest.fixture(scope='module')
def demo_map():
    return load_map(os.path.join(REPO, 'maps', 'demo_building.osm'))


def test_map_approach_poses_for_every_semantic_node(demo_map):
    from osmag_llm.map.geometry import point_in_polygon
    from osmag_llm.sim.walls import distance_to_walls, level_walls, segment_blocked
    ap = MapApproacher(demo_map)
    walls = {lv: level_walls(demo_map, lv) for lv in demo_map.levels()}
    failures = []
    for sn in demo_map.semantic_nodes.values():
        room = demo_map.areas[sn.room]
        n = ResponseNode(room.sid, room.name, sn.level, sn.sid, sn.kind, sn.label, sn.x, sn.y, sn.z or 0.0)
        try:
            p = ap.approach(n)
        except StepError as exc:
            failures.append(str(exc))
            continue
        assert point_in_polygon((p.x, p.y), room.polygon), sn.sid
        assert distance_to_walls(walls[sn.level], (p.x, p.y)) >= 0.4 - 1e-9, sn.sid
        if sn.kind == 'object':
            d = math.hypot(p.x - sn.x, p.y - sn.y)
            assert 0.6 - 1e-9 <= d <= 1.5 + 1e-9, sn.sid
            assert not segment_blocked(walls[sn.level], (p.x, p.y), (sn.x, sn.y), 0.3), sn.sid
            assert abs(math.atan2(sn.y - p.y, sn.x - p.x) - p.yaw) < 1e-6         # faces the object
        else:
            assert p.yaw == pytest.approx(sn.yaw)
    assert failures == []


def test_map_approach_prefers_the_room_interior_and_rooms(demo_map):
    ap = MapApproacher(demo_map)
    kettle = [s for s in demo_map.semantic_nodes.values() if s.label == 'kettle'][0]   # on the east counter
    kitchen = demo_map.areas[kettle.room]
    p = ap.approach(ResponseNode(kitchen.sid, 'kitchen', '1', kettle.sid, 'object', 'kettle', kettle.x, kettle.y))
    assert p.x < kettle.x - 0.8 and math.hypot(p.x - kettle.x, p.y - kettle.y) == pytest.approx(1.0)
    r = ap.approach(ResponseNode(kitchen.sid, 'kitchen', '1', kitchen.sid, 'room', 'kitchen', 0.0, 0.0))
    from osmag_llm.map.geometry import point_in_polygon
    assert point_in_polygon((r.x, r.y), kitchen.polygon) and r.source == 'room'


# ------------------------------------------------------------------------------------------------ contracts
def test_outcome_constants_match_the_action():
    text = open(os.path.join(REPO, 'action', 'FindObject.action')).read()
    result = text.split('---')[1]
    consts = dict((m.group(1), int(m.group(2))) for m in re.finditer(r'^uint32 ([A-Z_]+)=(\d+)', result, re.M))
    assert consts == dict((name, code) for code, name in t.OUTCOME_NAMES.items())


def test_config_yaml_matches_the_defaults():
    with open(os.path.join(REPO, 'config', 'executive.yaml')) as f:
        y = yaml.safe_load(f)
    defaults = ExecutiveConfig().__dict__
    for k, v in defaults.items():
        assert k in y, 'config/executive.yaml lacks %s' % k
        assert y[k] == v, k
    assert ExecutiveConfig.from_dict(dict((k, y[k]) for k in defaults)).__dict__ == defaults
    with pytest.raises(ValueError, match='unknown executive parameter'):
        ExecutiveConfig.from_dict({'navigation_timout_s': 3})
    with pytest.raises(ValueError, match='must be > 0'):
        ExecutiveConfig.from_dict({'detection_timeout_s': 0})
    with pytest.raises(ValueError, match='is not a bool'):
        ExecutiveConfig.from_dict({'skip_other_levels': 'maybe'})


def test_docs_list_every_parameter():
    doc = open(os.path.join(REPO, 'docs', 'executive.md')).read()
    with open(os.path.join(REPO, 'config', 'executive.yaml')) as f:
        y = yaml.safe_load(f)
    names = []
    for k, v in y.items():
        names.extend(['%s/%s' % (k, kk) for kk in v] if isinstance(v, dict) else [k])
    missing = [n for n in names if '`~%s`' % n not in doc]
    assert missing == []
