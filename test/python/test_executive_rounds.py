"""The search past the first answer (ROS-free): rounds with what was searched, the sweep, the room and distance
budgets, BAD_GOAL, the expected-cost order (one path-length call per choice, Euclidean fallback), levels (skipped
and named, or visited through change_level), systemic failures, detection on the way, the observation sink."""
import math
import os
import threading

import pytest

from osmag_llm.executive import (Answer, DetectResult, ExecutiveConfig, NavResult, Pose2D, ResponseNode,
                                 SearchExecutive)
from osmag_llm.executive import types as t
from osmag_llm.executive.interfaces import (Approacher, Detector, Navigator, ObservationSink, PathLengths, Retriever,
                                            SystemCheck)

DEMO = os.path.join(os.path.dirname(__file__), '..', '..', 'maps', 'demo_building.osm')


def room_node(rid, x, y, level='1', k=1):
    """Node k of room ``rid`` (rooms are 10 m apart along x; nodes 1 m apart inside)."""
    return ResponseNode(rid, 'room ' + rid, level, '%s.n%d' % (rid, k), 'object', 'cup holder',
                        float(x + k - 1), float(y), 0.8, k)


class Building(object):
    """Rooms r0..r{n-1} on a line, the object in one of them; the robot drives straight lines."""

    def __init__(self, n_rooms=20, object_room='r7', level_of=None):
        self.rooms = ['r%d' % i for i in range(n_rooms)]
        self.object_room = object_room
        self.level_of = level_of or {}
        self.robot = (0.0, 0.0)
        self.level = '1'
        self.odo = 0.0
        self.now = 0.0

    def nodes(self, rid):
        i = int(rid[1:])
        return [room_node(rid, 10.0 * i, 0.0, self.level_of.get(rid, '1'), k) for k in (1, 2)]


class RankRetriever(Retriever):
    """Answers 3 rooms in a fixed ranking, honouring the exclusions like the real retriever."""

    def __init__(self, b, ranking):
        self.b, self.ranking, self.requests, self.sweeps = b, ranking, [], []

    def retrieve(self, query, mode, timeout_s, should_stop):
        raise AssertionError('retrieve_round is used')

    def retrieve_round(self, req, should_stop):
        self.requests.append(req)
        out = []
        for rid in self.ranking:
            ns = [n for n in self.b.nodes(rid) if n.node_id not in req.exclude_node_ids]
            if ns and rid not in req.searched_room_ids:
                out.extend(ns)
            if len(set(n.room_id for n in out)) == 3:
                break
        return Answer(out, True, 'fake', 'fake')

    def sweep_rooms(self, query, object_name, robot_level, searched_room_ids, timeout_s):
        self.sweeps.append(list(searched_room_ids))
        rest = [r for r in self.b.rooms if r not in searched_room_ids]
        return [(ResponseNode(r, 'room ' + r, '1', r, 'room', 'room ' + r, 10.0 * int(r[1:]) + 0.5, 0.0),
                 1.0 / (1 + int(r[1:]))) for r in rest]


class Approach(Approacher):
    def approach(self, n, timeout_s):
        return Pose2D(n.x, n.y - 1.0, math.pi / 2)


class LineNav(Navigator):
    def __init__(self, b, can_change=False):
        self.b, self.goals, self.can_change, self.changes = b, [], can_change, []

    def navigate(self, pose, timeout_s, should_stop):
        self.goals.append((pose.x, pose.y))
        self.b.odo += math.hypot(pose.x - self.b.robot[0], pose.y - self.b.robot[1])
        self.b.robot = (pose.x, pose.y)
        self.b.now += 1.0
        return NavResult(True)

    def robot_pose(self):
        return Pose2D(self.b.robot[0], self.b.robot[1], 0.0)

    def can_change_level(self):
        return self.can_change

    def change_level(self, to_level, timeout_s, should_stop):
        self.changes.append(to_level)
        self.b.level = to_level
        return NavResult(True)


class RoomDetector(Detector):
    def __init__(self, b):
        self.b, self.calls = b, 0

    def detect(self, object_name, hint, timeout_s, should_stop):
        self.calls += 1
        i = int(self.b.object_room[1:])
        x = self.b.robot[0]
        if 10.0 * i - 0.5 <= x <= 10.0 * i + 2.5:
            return DetectResult(True, True, 'SUCCESS', 'seen', (10.0 * i + 1.0, 0.5, 0.8), 'osmag', 0.9, 1)
        return DetectResult(False, True, 'NOT_FOUND', '')


def run(b, ranking, cfg=None, nav=None, **kw):
    rt = RankRetriever(b, ranking)
    nav = nav or LineNav(b)
    det = RoomDetector(b)
    pl = kw.pop('path_lengths', None)
    obs = kw.pop('observations', None)
    sc = kw.pop('system_check', None)
    ex = SearchExecutive(rt, Approach(), nav, det, cfg or ExecutiveConfig(), odometer=lambda: b.odo,
                         current_level=lambda: b.level, clock=lambda: b.now, path_lengths=pl, observations=obs,
                         system_check=sc)
    return ex, ex.run('find the cup holder', **kw), rt, nav, det


def test_a_later_round_finds_what_the_first_answer_missed():
    b = Building(object_room='r7')
    ex, res, rt, nav, _ = run(b, ['r2', 'r3', 'r4', 'r5', 'r6', 'r7', 'r8'])
    assert res.found and res.outcome == t.SUCCESS and res.node.room_id == 'r7'
    assert len(res.rounds) == 2 and res.rounds[0].ended == t.ROUND_EXHAUSTED and res.rounds[1].ended == t.ROUND_FOUND
    assert res.rounds[0].room_ids == ['r2', 'r3', 'r4'] and 'r7' in res.rounds[1].room_ids
    # the second request carried what was searched, and the robot's level
    req = rt.requests[1]
    assert set(req.exclude_node_ids) >= {'r2.n1', 'r2.n2', 'r3.n1', 'r4.n2'}
    assert req.searched_room_ids == ['r2', 'r3', 'r4'] and req.robot_level == '1' and req.round == 2
    assert res.rooms_visited == 6 and 'round 2' in res.message
    assert all(v.round == 2 for v in res.visits[6:])
    assert 'round 1 (retrieval): rooms [room r2, room r3, room r4]' in res.rounds[0].line()


def test_the_sweep_finds_a_never_mapped_object():
    b = Building(object_room='r11')
    cfg = ExecutiveConfig(max_rounds=1, budget_rooms=15)
    ex, res, rt, _, _ = run(b, ['r2', 'r3', 'r4'], cfg)
    assert res.found and res.node.kind == 'room' and res.node.room_id == 'r11'
    assert [r.source for r in res.rounds] == ['retrieval', 'sweep'] and rt.sweeps == [['r2', 'r3', 'r4']]
    # sweep without rooms left / switched off: NOT_FOUND after the answer
    ex, res, rt, _, _ = run(Building(object_room='r11'), ['r2', 'r3', 'r4'], ExecutiveConfig(max_rounds=1,
                                                                                            sweep=False))
    assert res.outcome == t.NOT_FOUND and rt.sweeps == [] and 'in 1 round(s)' in res.message


def test_the_room_budget_ends_the_search():
    b = Building(object_room='r19')
    ex, res, rt, nav, _ = run(b, ['r%d' % i for i in range(1, 19)], budget_rooms=4)
    assert res.outcome == t.BUDGET_EXHAUSTED and not res.found
    assert res.rooms_visited == 4 and 'budget_rooms 4 spent' in res.message
    assert len(set(round(x / 10) for x, _ in nav.goals)) == 4
    assert res.rounds[-1].ended == t.ROUND_BUDGET
    # the default comes from the config
    ex, res, rt, nav, _ = run(Building(object_room='r19'), ['r%d' % i for i in range(1, 19)],
                              ExecutiveConfig(budget_rooms=5, sweep=False))
    assert res.outcome == t.BUDGET_EXHAUSTED and res.rooms_visited == 5


def test_the_distance_budget_ends_the_search():
    b = Building(object_room='r19')
    ex, res, rt, nav, _ = run(b, ['r%d' % i for i in range(1, 19)], budget_distance_m=35.0)
    assert res.outcome == t.BUDGET_EXHAUSTED and 'budget_distance_m 35.0 m spent' in res.message
    assert res.path_length_m >= 35.0 and res.path_length_m < 35.0 + 12.0


@pytest.mark.parametrize('field, value', [('budget_rooms', -1), ('budget_distance_m', float('nan')),
                                          ('budget_distance_m', float('inf')), ('budget_distance_m', -2.0),
                                          ('timeout_s', -1.0), ('budget_rooms', 'many')])
def test_bad_budgets_are_bad_goal(field, value):
    b = Building()
    ex, res, rt, nav, _ = run(b, ['r1'], **{field: value})
    assert res.outcome == t.BAD_GOAL and field in res.message
    assert rt.requests == [] and nav.goals == []


def test_an_object_name_too_long_for_the_detector_is_bad_goal():
    b = Building()
    ex, res, rt, nav, _ = run(b, ['r1'], object_name='x' * 100000)
    assert res.outcome == t.BAD_GOAL and 'object must be at most 200 characters, got 100000' in res.message
    assert rt.requests == [] and nav.goals == []
    ex, res, rt, nav, _ = run(b, ['r1'], object_name='cup holder')
    assert res.outcome != t.BAD_GOAL


class CountingLengths(PathLengths):
    def __init__(self, unreachable=()):
        self.calls, self.unreachable = [], set(unreachable)

    def lengths(self, start, goals, start_level='', goal_levels=None, timeout_s=5.0):
        self.calls.append(len(goals))
        return [-1.0 if round(g.x / 10) in self.unreachable else abs(g.x - start.x) + abs(g.y - start.y)
                for g in goals]


def test_cost_order_visits_a_near_likely_room_before_a_far_first_ranked_one():
    # ranking r15, r1, r2: r15 is 150 m away, r1 10 m; the object is in r15
    b = Building(object_room='r15')
    pl = CountingLengths()
    ex, res, rt, nav, _ = run(b, ['r15', 'r1', 'r2'], path_lengths=pl)
    assert res.found
    first_rooms = [int(round(x / 10)) for x, _ in nav.goals]
    assert first_rooms[:2] == [1, 1] and first_rooms[-1] == 15
    assert pl.calls == [6, 4, 2] and ex.order.calls == 3          # one call per choice of the next room
    # rank order: the first-ranked room first, whatever the distance
    b = Building(object_room='r15')
    ex, res, rt, nav, _ = run(b, ['r15', 'r1', 'r2'], ExecutiveConfig(order='rank'), path_lengths=CountingLengths())
    assert [int(round(x / 10)) for x, _ in nav.goals] == [15]


def test_rooms_the_planner_cannot_reach_are_not_driven_to():
    b = Building(object_room='r9')
    ex, res, rt, nav, _ = run(b, ['r1', 'r2', 'r3'], ExecutiveConfig(max_rounds=1, sweep=False),
                              path_lengths=CountingLengths(unreachable=[1]))
    assert res.outcome == t.NOT_FOUND and nav.goals and all(int(round(x / 10)) != 1 for x, _ in nav.goals)
    assert [v.status for v in res.visits if v.node.room_id == 'r1'] == [t.NAV_FAILED, t.NAV_FAILED]


def test_a_failing_path_length_service_falls_back_to_euclidean(caplog):
    class Broken(PathLengths):
        def lengths(self, *a, **k):
            raise RuntimeError('osmag/path_lengths is not available')
    b = Building(object_room='r15')
    ex, res, rt, nav, _ = run(b, ['r15', 'r1', 'r2'], path_lengths=Broken())
    assert res.found and int(round(nav.goals[0][0] / 10)) == 1
    assert sum('Euclidean' in r.getMessage() for r in caplog.records) == 1       # logged once


def test_other_levels_come_last_or_are_named():
    lv = {'r1': '2', 'r2': '1', 'r3': '2'}
    b = Building(object_room='r3', level_of=lv)
    ex, res, rt, nav, _ = run(b, ['r1', 'r2', 'r3'], ExecutiveConfig(max_rounds=1, sweep=False))
    assert res.outcome == t.NOT_FOUND and 'not searched on other levels' in res.message and 'r3.n1' in res.message
    assert all(int(round(x / 10)) == 2 for x, _ in nav.goals)
    # the navigator can change level: this level's room first, then the others, through change_level
    b = Building(object_room='r3', level_of=lv)
    nav = LineNav(b, can_change=True)
    ex, res, rt, nav, _ = run(b, ['r1', 'r2', 'r3'], ExecutiveConfig(skip_other_levels=False, max_rounds=1), nav=nav)
    assert res.found and int(round(nav.goals[0][0] / 10)) == 2 and nav.changes == ['2']


def test_a_systemic_failure_is_one_outcome():
    class NoTf(SystemCheck):
        def __init__(self):
            self.timeouts = []

        def wait_ready(self, timeout_s, should_stop):
            self.timeouts.append(timeout_s)
            return 'no tf map -> base_link after 2.0 s'
    sc = NoTf()
    b = Building()
    ex, res, rt, nav, _ = run(b, ['r1'], ExecutiveConfig(system_wait_s=2.0), system_check=sc)
    assert res.outcome == t.SYSTEM_UNAVAILABLE and 'no tf' in res.message and sc.timeouts == [2.0]
    assert rt.requests == [] and nav.goals == []

    class DeadNav(LineNav):
        def navigate(self, pose, timeout_s, should_stop):
            raise t.SystemUnavailable('no move_base action server (waited 10.0 s)')
    b = Building()
    ex, res, rt, nav, det = run(b, ['r1', 'r2', 'r3'], nav=DeadNav(b))
    assert res.outcome == t.SYSTEM_UNAVAILABLE and 'move_base' in res.message
    assert det.calls == 0 and [v.status for v in res.visits].count(t.INTERRUPTED) == 1


class WatchingDetector(RoomDetector):
    """Sees the object while driving past it (x within 1 m of it), as the WATCH mode would."""

    def __init__(self, b, confirm=True):
        RoomDetector.__init__(self, b)
        self.confirm, self.watching, self.hit, self.hints = confirm, False, None, []

    def watch_start(self, object_name, timeout_s):
        self.watching, self.hit = True, None
        return True

    def watch_hit(self):
        return self.hit

    def watch_stop(self):
        self.watching = False

    def detect(self, object_name, hint, timeout_s, should_stop):
        self.hints.append(hint)
        if not self.confirm:
            return DetectResult(False, True, 'NOT_FOUND', '')
        return RoomDetector.detect(self, object_name, hint, timeout_s, should_stop)


class StepNav(LineNav):
    """Drives in 1 m steps, polling should_stop (a hit on the way stops it where it is)."""

    def __init__(self, b, det, raises=False):
        LineNav.__init__(self, b)
        self.det, self.raises = det, raises

    def navigate(self, pose, timeout_s, should_stop):
        self.goals.append((pose.x, pose.y))
        ox = 10.0 * int(self.b.object_room[1:]) + 1.0
        while math.hypot(pose.x - self.b.robot[0], pose.y - self.b.robot[1]) > 1e-6:
            dx, dy = pose.x - self.b.robot[0], pose.y - self.b.robot[1]
            d = math.hypot(dx, dy)
            s = min(1.0, d)
            self.b.robot = (self.b.robot[0] + dx / d * s, self.b.robot[1] + dy / d * s)
            self.b.odo += s
            if self.det.watching and abs(self.b.robot[0] - ox) < 1.0 and self.det.hit is None:
                self.det.hit = DetectResult(True, True, 'SUCCESS', 'watch hit', (ox, 0.5, 0.8), 'osmag', 0.8)
            if should_stop():
                if self.raises:                       # as RosNavigator does: a cancelled goal raises
                    raise t.Preempted('while driving')
                return NavResult(False, 'stopped')
        return NavResult(True)


@pytest.mark.parametrize('raises', [False, True])
def test_a_hit_on_the_way_stops_the_robot_and_is_confirmed(raises):
    b = Building(object_room='r3')
    det = WatchingDetector(b)
    nav = StepNav(b, det, raises)
    ex = SearchExecutive(RankRetriever(b, ['r5']), Approach(), nav, det, ExecutiveConfig(max_rounds=1, sweep=False),
                         odometer=lambda: b.odo, current_level=lambda: b.level, clock=lambda: b.now)
    res = ex.run('find the cup holder')
    assert res.found and res.found_on_the_way and res.visits[0].on_the_way
    assert b.robot[0] < 33.0 and res.path_length_m < 33.0              # stopped near the object, not at r5
    assert det.hints[0] == ('osmag', (31.0, 0.5, 0.8)) and 'on the way to' in res.message
    # an unconfirmed hit: drive on to the node and search there
    b = Building(object_room='r3')
    det = WatchingDetector(b, confirm=False)
    ex = SearchExecutive(RankRetriever(b, ['r5']), Approach(), StepNav(b, det), det,
                         ExecutiveConfig(max_rounds=1, sweep=False), odometer=lambda: b.odo,
                         current_level=lambda: b.level, clock=lambda: b.now)
    res = ex.run('find the cup holder')
    assert not res.found and res.outcome == t.NOT_FOUND and b.robot[0] == pytest.approx(51.0)
    # on_the_way off: no watch
    b = Building(object_room='r3')
    det = WatchingDetector(b)
    ex = SearchExecutive(RankRetriever(b, ['r5']), Approach(), StepNav(b, det), det,
                         ExecutiveConfig(max_rounds=1, sweep=False, on_the_way=False), odometer=lambda: b.odo,
                         current_level=lambda: b.level, clock=lambda: b.now)
    assert ex.run('find the cup holder').outcome == t.NOT_FOUND


class Sink(ObservationSink):
    def __init__(self, fail=''):
        self.seen_, self.missed_, self.fail, self.commits = [], [], fail, 0

    def seen(self, node, object_name, position, level, confidence, frame_id=''):
        self.seen_.append((node.node_id, object_name, position, level, confidence))

    def missed(self, node, object_name):
        self.missed_.append(node.node_id)

    def commit(self):
        self.commits += 1
        return self.fail


def test_observations_are_recorded_and_a_write_failure_keeps_the_result():
    b = Building(object_room='r3')
    sink = Sink()
    ex, res, rt, nav, _ = run(b, ['r2', 'r3'], observations=sink)
    assert res.found and sink.missed_ == ['r2.n1', 'r2.n2'] and sink.commits == 1
    assert sink.seen_[0][:2] == (res.node.node_id, 'cup holder') and sink.seen_[0][2] == (31.0, 0.5, 0.8)
    sink = Sink(fail='observations file changed underneath (hash 1234 != 5678)')
    ex, res, rt, nav, _ = run(Building(object_room='r3'), ['r2', 'r3'], observations=sink)
    assert res.found and res.outcome == t.SUCCESS and 'observations not written: observations file changed' \
        in res.message and res.observation_message.startswith('observations file changed')
    # preempted: what was recorded is still committed
    stop = threading.Event()
    sink = Sink()
    b = Building(object_room='r9')

    class StopAfterTwo(LineNav):
        def navigate(self, pose, timeout_s, should_stop):
            if len(self.goals) == 2:
                stop.set()
                raise t.Preempted('cancelled')
            return LineNav.navigate(self, pose, timeout_s, should_stop)
    ex, res, rt, nav, _ = run(b, ['r2', 'r3'], nav=StopAfterTwo(b), observations=sink, should_stop=stop.is_set)
    assert res.outcome == t.PREEMPTED and sink.missed_ == ['r2.n1', 'r2.n2'] and sink.commits == 1


class TwoRoomSweep(RankRetriever):
    def sweep_rooms(self, query, object_name, robot_level, searched_room_ids, timeout_s):
        def room(i):
            return ResponseNode('r%d' % i, 'room r%d' % i, '1', 'r%d' % i, 'room', 'room', 10.0 * i + 0.5, 0.0)
        return [(room(15), 0.5), (room(5), 0.3)]          # the probable room is far, the less probable near


def sweep_two_rooms(object_room, query, **cfg):
    b = Building(object_room=object_room)
    rt = TwoRoomSweep(b, ['r2', 'r3', 'r4'])
    nav = LineNav(b)
    ex = SearchExecutive(rt, Approach(), nav, RoomDetector(b), ExecutiveConfig(max_rounds=1, **cfg),
                         odometer=lambda: b.odo, current_level=lambda: b.level, clock=lambda: b.now,
                         path_lengths=CountingLengths())
    return ex.run(query, budget_rooms=4), [int(round(x / 10)) for x, _ in nav.goals]


def test_the_sweep_takes_the_most_probable_rooms_the_budget_can_visit():
    # never mapped: the answer's cup holders are not umbrellas, so the sweep keeps the one room the budget allows
    res, rooms = sweep_two_rooms('r15', 'find the umbrella')
    assert res.found and res.node.room_id == 'r15' and res.rooms_visited == 4
    assert 5 not in rooms                                   # the near improbable room was left out
    # ... and when the object is in the room left out, the budget ended the search (not "not found")
    res, rooms = sweep_two_rooms('r5', 'find the umbrella')
    assert not res.found and res.outcome == t.BUDGET_EXHAUSTED and 'budget_rooms 4 spent' in res.message
    assert res.rounds[-1].ended == t.ROUND_BUDGET and res.rooms_visited == 4 and 5 not in rooms


def test_a_moved_objects_sweep_weighs_near_rooms_of_any_type():
    # moved: the map's own cup holders were searched and it was not there; it may be anywhere, and the near room
    # (less probable by type) competes with the far one on probability against travel (~sweep_moved_by_cost)
    res, rooms = sweep_two_rooms('r5', 'find the cup holder', sweep_moved_by_cost=True)
    assert res.found and res.node.room_id == 'r5' and res.rooms_visited == 4 and 15 not in rooms
    res, rooms = sweep_two_rooms('r5', 'find the cup holder')
    assert not res.found and 5 not in rooms and 15 in rooms                  # the default (off): as never mapped


def test_a_swept_room_is_searched_from_each_of_its_views_within_one_room_of_budget():
    class ViewSweep(RankRetriever):
        def room_views(self, node, radius_m, per_room):     # three stops 0.9 m apart along the room
            self.asked = (radius_m, per_room)
            return [t.ResponseNode(node.room_id, node.room_name, node.level,
                                   node.node_id if k == 0 else '%s/%d' % (node.node_id, k + 1), 'room', node.label,
                                   node.x + 0.9 * k, node.y) for k in range(3)]
    b = Building(object_room='r11')
    rt = ViewSweep(b, ['r2', 'r3', 'r4'])
    nav = LineNav(b)

    class FarCorner(RoomDetector):       # the object is seen from the room's third view only
        def detect(self, object_name, hint, timeout_s, should_stop):
            self.calls += 1
            if abs(self.b.robot[0] - 112.3) < 0.05:     # r11's node is at x = 110.5
                return DetectResult(True, True, 'SUCCESS', 'seen', (112.0, 0.5, 0.8), 'osmag', 0.9, 1)
            return DetectResult(False, True, 'NOT_FOUND', '')
    ex = SearchExecutive(rt, Approach(), nav, FarCorner(b), ExecutiveConfig(max_rounds=1, budget_rooms=15),
                         odometer=lambda: b.odo, current_level=lambda: b.level, clock=lambda: b.now)
    res = ex.run('find the cup holder')
    assert rt.asked == (3.5, 4)                           # the config's sweep_view_radius_m, sweep_points_per_room
    assert res.found and res.node.node_id == 'r11/3' and res.node.room_id == 'r11'
    sweep = res.rounds[-1]
    assert sweep.source == 'sweep' and sweep.node_ids.count('r11') == 1 and 'r11/2' in sweep.node_ids
    # three views of each swept room, budget counted in rooms: 3 answer rooms + r0, r1, r5.. r11 swept = 15 at most
    assert res.rooms_visited <= 15 and len(sweep.node_ids) == 3 * len(sweep.room_ids)


def test_a_map_node_counts_as_the_moved_object_only_when_it_is_at_least_as_specific():
    from osmag_llm.executive.search_state import map_node_missed

    def visit(kind, label, status=t.SEARCHED):
        v = t.Visit(ResponseNode('r', 'room', '1', 'n', kind, label, 0.0, 0.0))
        v.status = status
        return v
    assert map_node_missed([visit('object', 'electric kettle')], 'kettle')
    assert map_node_missed([visit('viewpoint', 'mugs, electric kettle, spoons')], 'kettle')
    assert not map_node_missed([visit('object', 'microphone')], 'podium microphone')
    assert not map_node_missed([visit('object', 'umbrella stand')], 'umbrella')
    assert not map_node_missed([visit('object', 'kettle', t.FOUND), visit('room', 'kettle')], 'kettle')


def test_the_sweep_leaves_out_corridors_it_drives_through_and_never_enters_stairs_or_elevators():
    class CorridorSweep(RankRetriever):     # r5 is a corridor, r6 an elevator (by usage tag or room type)
        def sweep_rooms(self, query, object_name, robot_level, searched_room_ids, timeout_s):
            return [(ResponseNode('r%d' % i, 'room r%d' % i, '1', 'r%d' % i, 'room', 'room', 10.0 * i + 0.5, 0.0),
                     p) for i, p in ((5, 0.5), (6, 0.4), (9, 0.3))]

        def transit_rooms(self):
            return {'r5': 'corridor', 'r6': 'elevator'}

    def sweep(object_room, **cfg):
        b = Building(object_room=object_room)
        nav = LineNav(b)
        ex = SearchExecutive(CorridorSweep(b, ['r2', 'r3', 'r4']), Approach(), nav, RoomDetector(b),
                             ExecutiveConfig(max_rounds=1, **cfg), odometer=lambda: b.odo,
                             current_level=lambda: b.level, clock=lambda: b.now)
        return ex.run('find the umbrella'), sorted(set(int(round(x / 10)) for x, _ in nav.goals))
    res, rooms = sweep('r9')
    assert res.found and res.node.room_id == 'r9' and 5 not in rooms and 6 not in rooms
    res, rooms = sweep('r5')
    assert not res.found and rooms == [2, 3, 4, 9]
    for cfg in ({'sweep_corridors': True}, {'on_the_way': False}):
        res, rooms = sweep('r5', **cfg)
        assert res.found and res.node.room_id == 'r5' and 6 not in rooms, cfg


def test_transit_kinds_trust_the_usage_tag_then_the_room_type():
    from osmag_llm.executive.local import transit_kinds
    from osmag_llm.map import load_map
    m = load_map(DEMO)
    tagged = dict((a.sid, a.usage) for a in m.areas.values() if a.usage in ('corridor', 'stairs', 'elevator'))
    assert sorted(set(tagged.values())) == ['corridor', 'elevator', 'stairs']
    lab, library = [[a for a in m.areas.values() if a.name == name][0] for name in ('robotics lab', 'library')]
    corridor = [sid for sid, k in tagged.items() if k == 'corridor'][0]
    lab.usage = library.usage = ''                      # as on maps without usage tags (ShanghaiTech has none)
    kinds = transit_kinds(m, {lab.sid: 'corridor', library.sid: 'library', corridor: 'office'})
    assert kinds[lab.sid] == 'corridor'                 # no usage tag: the room type decides
    assert kinds[corridor] == 'corridor'                # a usage tag wins over the room type
    assert dict((k, v) for k, v in kinds.items() if k != lab.sid) == tagged    # the library is no transit area


def test_usage_tags_are_read_as_the_room_typing_reads_them_and_levels_compare_as_levels():
    from osmag_llm.executive.local import sweep_nodes, transit_kinds
    from osmag_llm.map import load_map
    m = load_map(DEMO)
    names = {'stairs': 'Stairs', 'elevator': 'lift', '1F corridor': 'Corridor', '2F corridor': 'corridor;stairs'}
    for a in m.areas.values():
        if a.name in names:
            a.usage = names[a.name]
    kinds = transit_kinds(m, {})
    assert sorted(m.area_by_sid(s).name for s in kinds) == sorted(names)
    probs = dict((a.sid, 0.5) for a in m.areas.values() if a.sid)
    swept = [n.room_name for n, _ in sweep_nodes(m, probs, [], robot_level='1.0', this_level_only=True)]
    assert swept == [n.room_name for n, _ in sweep_nodes(m, probs, [], robot_level='1', this_level_only=True)]
    assert 'kitchen' in swept and 'stairs' not in swept and 'elevator' not in swept and 'office 201' not in swept


def test_a_moved_object_goes_to_the_sweep_once_every_map_node_of_it_was_searched():
    """The map's only cup holders (r2's two nodes) were searched in round 1 without it: the object moved, and a
    retrieval round on the map has nothing more to say, so the sweep comes next.  Another cup holder in the map
    not searched yet, or the switch off: round 2 is a retrieval round as before.  The round itself ends there too:
    its other rooms are the retriever's guesses, and the sweep orders the building's rooms from where the robot is."""
    from types import SimpleNamespace

    class MapRank(RankRetriever):       # a map of semantic nodes only: no rooms to type
        def transit_rooms(self):
            return {}

        def twins(self, *args, **kw):
            return []

    def search(map_nodes, **cfg):
        b = Building(object_room='r9')
        rt = MapRank(b, ['r2', 'r3', 'r4', 'r5', 'r6', 'r7', 'r8'])
        rt.map = SimpleNamespace(area_by_sid=lambda sid: None, semantic_nodes=dict(
            (sid, SimpleNamespace(kind='object', label='cup holder', observed=['cup holder'])) for sid in map_nodes))
        ex = SearchExecutive(rt, Approach(), LineNav(b), RoomDetector(b), ExecutiveConfig(budget_rooms=15, **cfg),
                             odometer=lambda: b.odo, current_level=lambda: b.level, clock=lambda: b.now)
        return ex.run('find the cup holder'), rt
    res, rt = search(['r2.n1', 'r2.n2'])
    assert res.found and res.node.room_id == 'r9' and len(rt.requests) == 1
    assert [r.source for r in res.rounds] == ['retrieval', 'sweep']
    # the round's other rooms (r3, r4: the retriever's guesses) gave way to the sweep once r2 was searched
    r1 = [v for v in res.visits if v.round == 1]
    assert [(v.node.node_id, v.status) for v in r1] == [('r2.n1', t.SEARCHED), ('r2.n2', t.SEARCHED)] + [
        (n, t.SKIPPED_MOVED) for n in ('r3.n1', 'r3.n2', 'r4.n1', 'r4.n2')]
    assert res.rounds[0].ended == t.ROUND_MOVED
    assert 'r3' in [v.node.room_id for v in res.visits if v.round == 2]    # still a room the sweep may choose
    for nodes, cfg in ((['r2.n1', 'r2.n2', 'r12.n1'], {}), (['r2.n1', 'r2.n2'], {'sweep_moved_early': False})):
        res, rt = search(nodes, **cfg)
        assert len(rt.requests) == 2 and [r.source for r in res.rounds][:2] == ['retrieval', 'retrieval'], cfg
        assert res.rounds[0].ended == t.ROUND_EXHAUSTED and t.SKIPPED_MOVED not in [v.status for v in res.visits]
