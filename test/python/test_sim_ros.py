"""The ROS sides of the simulator and the executive (needs the devel space: ``ros`` marker): generated FindObject
constants, ResponseNode conversion, the map_to_osmag parameter."""
import pytest

pytestmark = pytest.mark.ros


def test_find_object_constants_match_the_core():
    from osmag_llm.executive import types as t
    from osmag_llm.msg import FindObjectResult
    for code, name in t.OUTCOME_NAMES.items():
        assert getattr(FindObjectResult, name) == code


def test_response_node_conversion():
    from osmag_llm.executive.ros_steps import node_from_msg
    from osmag_llm.msg import ResponseNode
    m = ResponseNode(room_id='r1', room_name='kitchen', level='1;2', node_id='o1', kind='object', label='kettle',
                     rank=3)
    m.position.header.frame_id = 'osmag'
    m.position.point.x, m.position.point.y, m.position.point.z = 1.0, 2.0, 0.9
    n = node_from_msg(m)
    assert (n.node_id, n.kind, n.x, n.y, n.z, n.rank, n.frame_id) == ('o1', 'object', 1.0, 2.0, 0.9, 3, 'osmag')
    assert n.levels() == ['1', '2'] and n.raw is m


def test_a_goal_ends_when_its_action_server_goes_away():
    """The navigator (or detector) dies mid-goal: the wait ends once its connections were gone for the wait
    (lost_after_s), not at the goal's timeout; a server that stays connected is waited for as before."""
    import time
    from osmag_llm.executive.ros_steps import _ServerWatch, _wait

    class Client(object):
        def __init__(self, alive_for):
            self.t0, self.alive_for = time.monotonic(), alive_for

        def get_state(self):
            return 1                     # ACTIVE: the goal never ends by itself

        def wait_for_server(self, timeout):
            return time.monotonic() - self.t0 < self.alive_for

    t0 = time.monotonic()
    w = _ServerWatch(Client(0.5), (3, 4), 1.0)
    assert _wait(w, 30.0, lambda: False) == 'done' and w.lost
    assert 1.4 <= time.monotonic() - t0 < 4.0
    w = _ServerWatch(Client(1e9), (3, 4), 1.0)
    assert _wait(w, 2.5, lambda: False) == 'timeout' and not w.lost


def test_path_lengths_are_asked_in_batches_the_navigator_accepts(monkeypatch):
    """600 candidates (an unlimited budget on a 150-room building, 4 views a room) in batches of 256, the
    navigator's ~path_lengths_max_goals: one request of 600 is refused there, and the cost order fell back to
    straight lines."""
    from types import SimpleNamespace
    from osmag_llm.executive import ros_steps
    from osmag_llm.executive.types import Pose2D
    monkeypatch.setattr(ros_steps.rospy, 'wait_for_service', lambda *a, **k: None)
    sizes = []

    def proxy(req):
        sizes.append(len(req.goals))
        assert len(req.goal_levels) in (0, len(req.goals))
        return SimpleNamespace(success=len(req.goals) <= 256, message='too many',
                               lengths=[g.pose.position.x for g in req.goals])
    pl = ros_steps.RosPathLengths()
    pl.proxy = proxy
    goals = [Pose2D(float(i), 0.0, 0.0, 'osmag') for i in range(600)]
    assert pl.lengths(Pose2D(0.0, 0.0, 0.0, 'osmag'), goals) == [float(i) for i in range(600)]
    assert sizes == [256, 256, 88]


def test_map_to_osmag_parameter():
    from osmag_llm.sim.ros_node import _Fatal, read_transform
    t = read_transform({'x': 1.0, 'y': 2.0, 'yaw': 0.5}, '~map_to_osmag')
    assert (t.x, t.y, t.yaw) == (1.0, 2.0, 0.5)
    assert read_transform([1, 2, 0.5], 'p').yaw == 0.5
    assert read_transform(None, 'p').x == 0.0
    with pytest.raises(_Fatal, match='unknown key'):
        read_transform({'x': 1, 'z': 2}, 'p')
    with pytest.raises(_Fatal, match='scale 1 only'):
        read_transform({'scale': 2.0}, 'p')
    with pytest.raises(_Fatal, match='must be'):
        read_transform('abc', 'p')
