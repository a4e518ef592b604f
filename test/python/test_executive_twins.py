"""Other instances of an answer's object (executive/twins.py, ROS-free) on the demo map with the offline model:
same label, same level, same room type, nearest rooms first, none for a room the query names; and the search
going to the nearest instance instead of a far answer room."""
import math
import os

import pytest

from osmag_llm.executive import DetectResult, ExecutiveConfig, NavResult, Pose2D, SearchExecutive
from osmag_llm.executive.interfaces import Approacher, Detector, Navigator
from osmag_llm.executive.local import LocalRetriever
from osmag_llm.executive.twins import twins, with_twins
from osmag_llm.executive.types import ResponseNode
from osmag_llm.map import load_map
from osmag_llm.retrieval import RetrievalConfig, Retriever
from osmag_llm.retrieval.room_typing import most_likely_types

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
DEMO = os.path.join(REPO, 'maps', 'demo_building.osm')


@pytest.fixture(scope='module')
def demo():
    m = load_map(DEMO)
    return m, most_likely_types(m)


def node_of(m, sid):
    s = m.semantic_nodes[sid]
    a = m.areas[s.room]
    return ResponseNode(a.sid, a.name, s.level, sid, s.kind, s.label, s.x, s.y, s.z or 0.0)


def desks(m):
    return [sid for sid, s in m.semantic_nodes.items() if s.kind == 'object' and s.label == 'desk']


def test_twins_are_the_same_thing_on_the_same_level_in_rooms_of_the_same_type(demo):
    m, types = demo
    d201 = [sid for sid in desks(m) if m.areas[m.semantic_nodes[sid].room].name == 'office 201'][0]
    src = node_of(m, d201)
    near = node_of(m, [sid for sid in desks(m) if m.areas[m.semantic_nodes[sid].room].name == 'office 204'][0])
    out = twins(m, [src], 'desk', 'find the desk', types, (near.x, near.y), 10)
    rooms = [n.room_name for n, _ in out]
    assert rooms[0] == 'office 204' and all(srcid == src.room_id for _, srcid in out)
    assert set(rooms) == {'office 202', 'office 203', 'office 204', 'open office'}     # office 101: level 1
    assert all(n.kind == 'object' and n.label == 'desk' and n.level == '2' for n, _ in out)
    assert len(set(rooms)) == len(rooms)                                               # one node per room
    dist = [math.hypot(n.x - near.x, n.y - near.y) for n, _ in out]
    assert dist == sorted(dist)
    assert [n.room_name for n, _ in twins(m, [src], 'desk', 'find the desk', types, (near.x, near.y), 2)] == \
        rooms[:2]
    # none: a room phrase in the query, another label, a kind that is not an object, no limit, a skipped room
    assert twins(m, [src], 'desk', 'find the desk in office 201', types, None, 10) == []
    assert twins(m, [src], 'desk', 'a desk in an office', types, None, 10) == []
    assert len(twins(m, [src], 'desk', 'the desk on the second floor', types, None, 10)) == 4   # the level stays
    assert twins(m, [src], 'desk lamp', 'find the desk lamp', types, None, 10) == []
    vp = ResponseNode(src.room_id, src.room_name, '2', 'v1', 'viewpoint', 'desk', src.x, src.y)
    assert twins(m, [vp], 'desk', 'find the desk', types, None, 10) == []
    assert twins(m, [src], 'desk', 'find the desk', types, None, 0) == []
    skip = [n.room_id for n, _ in out if n.room_name == 'office 204']
    assert 'office 204' not in [n.room_name for n, _ in twins(m, [src], 'desk', 'find the desk', types, None, 10,
                                                                skip)]
    # a room type of its own: the lobby's chair has no twins (the kitchen's, the meeting rooms' are other types)
    chair = [sid for sid, s in m.semantic_nodes.items() if s.label == 'chair' and
             m.areas[s.room].name == 'lobby'][0]
    assert twins(m, [node_of(m, chair)], 'chair', 'find a chair', types, None, 10) == []


def test_a_twin_room_is_as_likely_as_the_answer_room_it_stands_for():
    a = [ResponseNode('rA', 'A', '1', 'a1', 'object', 'desk', 0, 0), ResponseNode('rA', 'A', '1', 'a2', 'object',
                                                                                 'lamp', 0, 0),
         ResponseNode('rB', 'B', '1', 'b1', 'object', 'desk', 0, 0)]
    tw = [(ResponseNode('rC', 'C', '1', 'c1', 'object', 'desk', 0, 0), 'rB')]
    nodes, p = with_twins(a, tw, 0.5)
    assert [n.node_id for n in nodes] == ['a1', 'a2', 'b1', 'c1'] and p == {'rA': 1.0, 'rB': 0.5, 'rC': 0.5}
    assert with_twins(a, [], 0.5) == (a, None)


class Robot(Navigator, Approacher, Detector):
    """Stands at each node (approach = the node), drives straight lines, sees the goal desk within 1.5 m."""

    def __init__(self, x, y, goal):
        self.x, self.y, self.goal, self.odo, self.goals = x, y, goal, 0.0, []

    def approach(self, node, timeout_s):
        return Pose2D(node.x, node.y, 0.0)

    def navigate(self, pose, timeout_s, should_stop):
        self.odo += math.hypot(pose.x - self.x, pose.y - self.y)
        self.x, self.y = pose.x, pose.y
        self.goals.append((pose.x, pose.y))
        return NavResult(True)

    def robot_pose(self):
        return Pose2D(self.x, self.y, 0.0)

    def detect(self, object_name, hint, timeout_s, should_stop):
        if math.hypot(self.goal.x - self.x, self.goal.y - self.y) < 1.5:
            return DetectResult(True, True, 'SUCCESS', 'seen', (self.goal.x, self.goal.y, 0.7), 'osmag', 0.9, 1)
        return DetectResult(False, True, 'NOT_FOUND', '')


def test_the_search_goes_to_the_nearest_desk_not_to_a_far_answer_room(demo):
    m, _ = demo
    rt = Retriever(m, RetrievalConfig(response_cache=False))
    answer = rt.retrieve('find the desk', robot_level='2')
    assert answer.ok
    answered = set(n.room_id for n in answer.nodes)
    # the robot stands in a level-2 office whose desk the answer does not name
    other = [sid for sid in desks(m) if m.semantic_nodes[sid].level == '2' and
             m.areas[m.semantic_nodes[sid].room].sid not in answered]
    assert other, 'the demo answer names every level-2 office with a desk'
    goal = node_of(m, other[0])

    def search(**cfg):
        robot = Robot(goal.x + 1.0, goal.y, goal)
        ex = SearchExecutive(LocalRetriever(rt, m), robot, robot, robot, ExecutiveConfig(max_rounds=1, **cfg),
                             odometer=lambda: robot.odo, current_level=lambda: '2')
        return ex.run('find the desk', object_name='desk'), robot
    res, robot = search()
    assert res.found and res.node.room_id == goal.room_id and res.nodes_visited == 1, res.message
    assert robot.odo < 1.5
    res, robot = search(twin_rooms=0, sweep=False)     # off: the answer's rooms only, and this desk is in none
    assert not res.found and robot.odo > 3.0
    assert set(v.node.room_id for v in res.visits) == answered
