"""The executive's level changes (ROS-free): LevelChanger (connector choice: elevators only by default, nearest by
planned length; drive in, ChangeLevel goal, outcomes, waiting for osmag/current_level, preemption) on the demo
building, and the search taking other-level nodes through it (their approach poses asked once the robot is on their
level; without a level change they are skipped, named)."""
import math
import os

import pytest

from osmag_llm.executive import (Answer, DetectResult, ExecutiveConfig, NavResult, Pose2D, ResponseNode,
                                 SearchExecutive)
from osmag_llm.executive import types as t
from osmag_llm.executive.interfaces import Approacher, Detector, Navigator, PathLengths, Retriever
from osmag_llm.executive.level_steps import NO_RESULT, ChangeLevelClient, LevelChanger
from osmag_llm.level_change.connectors import BAD_GOAL, SUCCESS, TIMEOUT
from osmag_llm.map import load_map

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
ELEVATOR = (5.0, 11.0, 7.5, 13.5)       # way -5005 (levels 1;2); the stairs -5004 are x 2..5, y 11..18


@pytest.fixture(scope='module')
def demo():
    return load_map(os.path.join(REPO, 'maps', 'demo_building.osm'))


class Clock(object):
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now

    def sleep(self, s):
        self.now += s


class Robot(object):
    """The fake robot: where it is and on which level."""
    def __init__(self, x=8.0, y=10.0, level='1'):
        self.x, self.y, self.level = x, y, level


class FakeClient(ChangeLevelClient):
    """A ChangeLevel server: ``outcome`` after ``ride_polls`` polls; SUCCESS moves the robot's level when
    ``follow``."""
    name = '/change_level'

    def __init__(self, robot, outcome=SUCCESS, ride_polls=3, server=True, follow=True, message='rode'):
        self.robot, self.outcome, self.ride_polls, self.server, self.follow = robot, outcome, ride_polls, server, follow
        self.message, self.goals, self.cancels, self.polls = message, [], 0, 0

    def wait_server(self, timeout_s):
        return self.server

    def send(self, connector_area_id, from_level, to_level, timeout_s):
        self.goals.append((connector_area_id, from_level, to_level, timeout_s))
        self.polls = 0

    def result(self):
        self.polls += 1
        if self.outcome is None or self.polls < self.ride_polls:
            return None
        if self.outcome == SUCCESS and self.follow:
            self.robot.level = self.goals[-1][2]
        return (self.outcome, self.message, self.goals[-1][2] if self.outcome == SUCCESS else '')

    def cancel(self):
        self.cancels += 1


class Nav(Navigator):
    def __init__(self, robot, fail=False):
        self.robot, self.fail, self.goals = robot, fail, []

    def navigate(self, pose, timeout_s, should_stop):
        self.goals.append((pose.x, pose.y, self.robot.level))
        if self.fail:
            return NavResult(False, 'no path')
        self.robot.x, self.robot.y = pose.x, pose.y
        return NavResult(True, 'arrived')

    def robot_pose(self):
        return Pose2D(self.robot.x, self.robot.y, 0.0)


def changer(demo, robot, client, clock, **kw):
    return LevelChanger(client, demo, current_level=lambda: robot.level, clock=clock, sleep=clock.sleep, **kw)


def inside(x, y, box):
    return box[0] < x < box[2] and box[1] < y < box[3]


def test_rides_the_elevator_never_the_stairs(demo):
    robot, clock = Robot(), Clock()
    cl = FakeClient(robot)
    ch = changer(demo, robot, cl, clock)
    assert ch.available() and [a.id for a in ch.connectors] == ['-5005']
    nav = Nav(robot)
    r = ch.change(nav, '2', 60.0, lambda: False)
    assert r.ok, r.message
    assert 'elevator' in r.message and 'level 1 to level 2' in r.message
    assert len(nav.goals) == 1 and inside(nav.goals[0][0], nav.goals[0][1], ELEVATOR), nav.goals
    assert cl.goals[0][:3] == ('-5005', '1', '2') and robot.level == '2'
    assert ch.change(nav, '2.0', 60.0, lambda: False).message == 'already on level 2.0'
    # stairs allowed (a legged robot): the nearer connector by straight line from (3.5, 19) is the stairs
    robot2 = Robot(3.5, 19.0)
    ch2 = changer(demo, robot2, FakeClient(robot2), Clock(), usages=('stairs', 'elevator'))
    area, pose, d = ch2.choose(Pose2D(3.5, 19.0, 0.0), '1', '2')
    assert area.id == '-5004' and d == pytest.approx(math.hypot(pose.x - 3.5, pose.y - 19.0))


def test_the_planned_length_chooses_the_connector(demo):
    class Lengths(PathLengths):
        def __init__(self, out):
            self.out, self.calls = out, 0

        def lengths(self, start, goals, start_level='', goal_levels=None, timeout_s=5.0):
            self.calls += 1
            return self.out(goals)

    robot = Robot(3.5, 19.0)
    # the planner says the stairs are far (a closed door): the elevator wins although the stairs are nearer
    pl = Lengths(lambda goals: [99.0 if g.x < 5.0 else 12.0 for g in goals])
    ch = changer(demo, robot, FakeClient(robot), Clock(), usages=('stairs', 'elevator'), path_lengths=pl)
    area, _, d = ch.choose(Pose2D(3.5, 19.0, 0.0), '1', '2')
    assert area.id == '-5005' and d == 12.0 and pl.calls == 1
    # unreachable everywhere: a named failure, no drive
    ch = changer(demo, robot, FakeClient(robot), Clock(), path_lengths=Lengths(lambda goals: [-1.0] * len(goals)))
    nav = Nav(robot)
    r = ch.change(nav, '2', 60.0, lambda: False)
    assert not r.ok and 'no planned path to a level connector' in r.message and not nav.goals

    # a broken planner: straight lines
    def broken(goals):
        raise RuntimeError('osmag/path_lengths is not available')
    ch = changer(demo, robot, FakeClient(robot), Clock(), path_lengths=Lengths(broken))
    assert ch.choose(Pose2D(3.5, 19.0, 0.0), '1', '2')[0].id == '-5005'


def test_unavailable_and_refused_changes_are_named(demo):
    robot, clock = Robot(), Clock()
    assert 'no level connector in the map (level_change_areas: escalator)' == changer(
        demo, robot, FakeClient(robot), clock, usages=('escalator',)).unavailable()
    assert 'no ~osmag_file' in LevelChanger(FakeClient(robot), None).unavailable()
    assert 'no /change_level action server' in changer(demo, robot, FakeClient(robot, server=False),
                                                       clock).unavailable()
    nav = Nav(robot)
    r = changer(demo, robot, FakeClient(robot), clock).change(nav, '7', 60.0, lambda: False)
    assert not r.ok and 'between level 1 and level 7' in r.message and not nav.goals
    unknown = Robot(level='')
    r = changer(demo, unknown, FakeClient(unknown), clock).change(Nav(unknown), '2', 60.0, lambda: False)
    assert not r.ok and 'level is unknown' in r.message
    r = changer(demo, robot, FakeClient(robot), clock).change(Nav(robot, fail=True), '2', 60.0, lambda: False)
    assert not r.ok and r.message.startswith("could not drive into way -5005 'elevator'") and 'no path' in r.message
    for outcome, text in ((TIMEOUT, 'TIMEOUT: nobody answered'), (BAD_GOAL, 'BAD_GOAL: nobody answered'),
                          (NO_RESULT, 'no result: nobody answered')):
        robot = Robot()
        r = changer(demo, robot, FakeClient(robot, outcome, message='nobody answered'), clock).change(
            Nav(robot), '2', 60.0, lambda: False)
        assert not r.ok and r.message == '/change_level ' + text and robot.level == '1'
    with pytest.raises(ValueError, match='level_switch_timeout_s'):
        LevelChanger(FakeClient(robot), demo, level_wait_s=0.0)


def test_a_silent_server_and_a_level_that_does_not_follow_end_bounded(demo):
    robot, clock = Robot(), Clock()
    cl = FakeClient(robot, outcome=None)        # never answers
    r = changer(demo, robot, cl, clock).change(Nav(robot), '2', 20.0, lambda: False)
    assert not r.ok and 'TIMEOUT: no result within' in r.message and cl.cancels == 1
    assert clock.now < 20.0 + 6.0
    robot, clock = Robot(), Clock()
    r = changer(demo, robot, FakeClient(robot, follow=False), clock, level_wait_s=3.0).change(
        Nav(robot), '2', 60.0, lambda: False)
    assert not r.ok and "SUCCESS, but the robot's level is still '1' after 3 s" in r.message
    # a fixed ~level follows the result through on_level
    robot, seen = Robot(), []

    def on_level(lv):
        seen.append(lv)
        robot.level = lv
    r = changer(demo, robot, FakeClient(robot, follow=False), Clock(), on_level=on_level).change(
        Nav(robot), '2', 60.0, lambda: False)
    assert r.ok and seen == ['2']


def test_preemption_during_the_ride_cancels_the_goal(demo):
    robot, clock = Robot(), Clock()
    cl = FakeClient(robot, ride_polls=50)
    polls = []

    def stop():
        polls.append(1)
        return len(polls) > 5
    with pytest.raises(t.Preempted, match="riding way -5005 'elevator'"):
        changer(demo, robot, cl, clock).change(Nav(robot), '2', 60.0, stop)
    assert cl.cancels == 1 and robot.level == '1'


# ---------------------------------------------------------------- the search across levels
class Retr(Retriever):
    def __init__(self, nodes):
        self.nodes = nodes

    def retrieve(self, query, mode, timeout_s, should_stop):
        return Answer(list(self.nodes), True, 'fake', 'fake')


class LevelApproacher(Approacher):
    """Approach poses exist only for nodes on the robot's level (as the navigator's grid service); ``lag``: so many
    calls on a new level fail first (the navigator's grid arrives after the level)."""
    def __init__(self, robot, lag=0):
        self.robot, self.calls, self.lag, self.last_level = robot, [], lag, robot.level

    def approach(self, n, timeout_s):
        self.calls.append((n.node_id, self.robot.level))
        if self.robot.level != self.last_level and self.lag > 0:
            self.lag -= 1
            raise t.StepError('not reachable (the old grid)')
        self.last_level = self.robot.level
        if not n.on_level(self.robot.level):
            raise t.StepError('%s is outside the level %s grid' % (n.node_id, self.robot.level))
        return Pose2D(n.x - 0.8, n.y, 0.0, 'osmag', 'fake')


class SearchNav(Nav):
    def __init__(self, robot, changer=None):
        Nav.__init__(self, robot)
        self.changer = changer

    def can_change_level(self):
        return self.changer is not None and self.changer.available()

    def change_level(self, to_level, timeout_s, should_stop):
        return self.changer.change(self, to_level, timeout_s, should_stop)


class Det(Detector):
    def __init__(self, robot, at):
        self.robot, self.at = robot, at

    def detect(self, object_name, hint, timeout_s, should_stop):
        lv, x, y = self.at
        if self.robot.level == lv and math.hypot(self.robot.x - x, self.robot.y - y) < 1.5:
            return DetectResult(True, True, 'SUCCESS', 'seen', (x, y, 0.8), 'osmag', 0.9, 1)
        return DetectResult(False, True, 'NOT_FOUND', 'not seen')


def lectern_nodes():
    return [ResponseNode('r1', 'meeting room', '1', 'n1', 'object', 'whiteboard', 14.0, 4.0, 1.0, 1),
            ResponseNode('r2', 'seminar room', '2', 'n2', 'object', 'lectern', 20.0, 4.0, 1.0, 2)]


@pytest.mark.parametrize('lag', [0, 2, 20])
def test_the_search_changes_level_for_an_other_level_node(demo, lag):
    robot, clock = Robot(), Clock()
    ch = changer(demo, robot, FakeClient(robot), clock)
    nav, appr = SearchNav(robot, ch), LevelApproacher(robot, lag)
    states = []
    ex = SearchExecutive(Retr(lectern_nodes()), appr, nav, Det(robot, ('2', 20.0, 4.0)),
                         ExecutiveConfig(skip_other_levels=False, max_rounds=1, sweep=False),
                         current_level=lambda: robot.level, clock=clock,
                         on_progress=lambda s, i, r: states.append(s), sleep=clock.sleep)
    t0 = clock.now
    res = ex.run('find the lectern', '', 'lectern', lambda: False)
    if lag > 10:        # the grid never came within approach_timeout_s (5 s, every 0.5 s): named, bounded
        assert not res.found and res.visits[1].status == t.APPROACH_FAILED and 'old grid' in res.visits[1].message
        assert 10 <= len(appr.calls) - 1 <= 11 and clock.now - t0 < 10.0
        return
    assert res.found and res.node.node_id == 'n2', res.message
    # this level's node first; the lectern's approach pose asked only on level 2 (again while the grid lags)
    assert appr.calls == [('n1', '1')] + [('n2', '2')] * (1 + lag)
    assert [g[2] for g in nav.goals] == ['1', '1', '2']     # the whiteboard, the elevator, the lectern
    assert inside(nav.goals[1][0], nav.goals[1][1], ELEVATOR)
    assert t.CHANGING_LEVEL in states and states.index(t.CHANGING_LEVEL) < len(states) - 1
    assert [v.status for v in res.visits] == [t.SEARCHED, t.FOUND]


def test_without_a_level_change_other_level_nodes_are_skipped_named(demo):
    for server in (False, True):
        robot = Robot()
        ch = changer(demo, robot, FakeClient(robot, server=server, outcome=TIMEOUT, message='no operator'), Clock())
        nav = SearchNav(robot, ch)
        ex = SearchExecutive(Retr(lectern_nodes()), LevelApproacher(robot), nav, Det(robot, ('2', 20.0, 4.0)),
                             ExecutiveConfig(skip_other_levels=False, max_rounds=1, sweep=False),
                             current_level=lambda: robot.level, clock=Clock())
        res = ex.run('find the lectern', '', 'lectern', lambda: False)
        assert not res.found and robot.level == '1'
        v = res.visits[1]
        if server:
            assert v.status == t.NAV_FAILED and 'level change to 2 failed: /change_level TIMEOUT: no operator' \
                == v.message
        else:
            assert v.status == t.SKIPPED_LEVEL and 'cannot change level' in v.message
        assert all(g[2] == '1' for g in nav.goals)
        assert any(inside(g[0], g[1], ELEVATOR) for g in nav.goals) == server     # drove in, the ride failed
