"""The operator implementation of ChangeLevel (osmag_llm.level_change.operator, ROS-free): a request is confirmed,
cancelled or times out exactly once; wrong ids are refused; the relocalization pose is the connector's on the new
level through that level's map -> osmag; ~map_to_osmag_levels errors name the key.  Demo map: elevator way -5005."""
import math
import os

import pytest

from osmag_llm.level_change import connectors as lc
from osmag_llm.level_change.operator import (OperatorRequest, Transform2D, parse_level_transforms,
                                             relocalization_pose)
from osmag_llm.map import load_map

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


@pytest.fixture(scope='module')
def elevator():
    m = load_map(os.path.join(REPO, 'maps', 'demo_building.osm'))
    # the operator takes the robot there: its position is not checked
    return lc.check_goal(m, lc.DEFAULT_LEVEL_CHANGE_AREAS, '-5005', '1', '2', None, '1')


def test_confirmed_once(elevator):
    r = OperatorRequest('r1', elevator, '1', '2', 60.0, start=100.0)
    assert 'elevator (way -5005) from level 1 to level 2' in r.instruction()
    assert r.poll(130.0) is None
    ok, msg = r.answer('r0', True, None, 131.0)
    assert not ok and "'r0' is not the pending request 'r1'" in msg
    ok, msg = r.answer('r1', True, ('map', 1.0, 2.0, 0.5), 131.0)
    assert ok and r.outcome == lc.SUCCESS and r.initial_pose == ('map', 1.0, 2.0, 0.5)
    ok, msg = r.answer('r1', False, None, 132.0)
    assert not ok and 'already ended' in msg and r.outcome == lc.SUCCESS


def test_cancel_and_timeout(elevator):
    r = OperatorRequest('r2', elevator, '1', '2', 10.0, start=0.0)
    assert r.answer('r2', False, None, 5.0)[0]
    assert r.outcome == lc.CANCELLED
    t = OperatorRequest('r3', elevator, '1', '2', 10.0, start=0.0)
    assert t.poll(10.0) is None
    assert t.poll(10.5) == lc.TIMEOUT
    assert 'within 10 s' in t.message
    ok, msg = t.answer('r3', True, None, 11.0)
    assert not ok and 'already ended' in msg
    with pytest.raises(ValueError, match='timeout_s'):
        OperatorRequest('r4', elevator, '1', '2', 0.0, start=0.0)


def test_relocalization_pose_through_the_level_transform(elevator):
    x, y = lc.arrival_point(elevator)
    assert elevator.contains((x, y))
    # identity: the connector's osmag pose
    px, py, pyaw = relocalization_pose(elevator, '2', {}, Transform2D(), 0.3)
    assert (px, py, pyaw) == pytest.approx((x, y, 0.3))
    # level 2's map is the osmag frame shifted by (1, -2) and turned 90 deg: p_osmag = R p_map + t
    t2 = Transform2D(1.0, -2.0, math.pi / 2)
    px, py, pyaw = relocalization_pose(elevator, '2', {'2': t2}, Transform2D(), 0.0)
    back = (-py + 1.0, px - 2.0)        # R(90) (px, py) + t
    assert back == pytest.approx((x, y))
    assert pyaw == pytest.approx(-math.pi / 2)


def test_level_transform_param_errors_name_the_key():
    got = parse_level_transforms({'1': {'x': 0.0}, 2: {'x': 1.0, 'y': 2.0, 'yaw': 0.1}}, '~map_to_osmag_levels')
    assert sorted(got) == ['1', '2'] and got['2'].yaw == 0.1
    assert parse_level_transforms('', '~m') == {}
    with pytest.raises(ValueError, match=r'~m/2: unknown key\(s\) scale'):
        parse_level_transforms({'2': {'scale': 2}}, '~m')
    with pytest.raises(ValueError, match='~m/1: not numbers'):
        parse_level_transforms({'1': {'x': 'a'}}, '~m')
    with pytest.raises(ValueError, match='must be a dict'):
        parse_level_transforms([1, 2], '~m')
