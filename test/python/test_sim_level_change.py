"""The simulator's ChangeLevel logic (osmag_llm.sim.level_change, ROS-free) on maps/demo_building.osm: two levels,
stairs (way -5004) and an elevator (way -5005, x 5..7.5, y 11..13.5) on both."""
import os

import pytest

from osmag_llm.map import load_map
from osmag_llm.sim import level_change as lc

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
DEMO_MAP = os.path.join(REPO, 'maps', 'demo_building.osm')
ELEVATOR, STAIRS = '-5005', '-5004'
IN_ELEVATOR = (6.2, 12.2)


@pytest.fixture(scope='module')
def demo():
    return load_map(DEMO_MAP)


def test_connectors_default_to_elevators_only(demo):
    assert [a.id for a in lc.connector_areas(demo)] == [ELEVATOR]
    both = sorted(a.id for a in lc.connector_areas(demo, ('elevator', 'stairs')))
    assert both == sorted([STAIRS, ELEVATOR])


def test_valid_goal_gives_the_connector(demo):
    area = lc.check_goal(demo, lc.DEFAULT_LEVEL_CHANGE_AREAS, ELEVATOR, '1', '2', IN_ELEVATOR, '1')
    assert area.id == ELEVATOR
    # from_level may be empty (the robot's level), "2.0" names level 2
    assert lc.check_goal(demo, ('elevator',), ELEVATOR, '', '2.0', IN_ELEVATOR, '1').id == ELEVATOR
    assert lc.target_level_name(demo, '2.0') == '2'


@pytest.mark.parametrize('cid, frm, to, xy, level, words', [
    ('', '1', '2', IN_ELEVATOR, '1', 'connector_area_id is empty'),
    ('-999', '1', '2', IN_ELEVATOR, '1', "'-999': no such area"),
    (STAIRS, '1', '2', (3.5, 14.0), '1', "'stairs' is not allowed"),
    (ELEVATOR, '2', '1', IN_ELEVATOR, '1', "from_level '2': the robot is on level '1'"),
    (ELEVATOR, '1', '', IN_ELEVATOR, '1', 'to_level is empty'),
    (ELEVATOR, '1', '1', IN_ELEVATOR, '1', 'already on it'),
    (ELEVATOR, '1', '3', IN_ELEVATOR, '1', 'not on both 1 and 3'),
    (ELEVATOR, '1', '2', (13.0, 13.3), '1', "not inside the connector way -5005 'elevator'"),
])
def test_bad_goals_are_refused_naming_the_field(demo, cid, frm, to, xy, level, words):
    with pytest.raises(lc.LevelChangeRefused) as ei:
        lc.check_goal(demo, lc.DEFAULT_LEVEL_CHANGE_AREAS, cid, frm, to, xy, level)
    assert ei.value.outcome == lc.BAD_GOAL
    assert words in str(ei.value)


def test_stairs_allowed_when_configured(demo):
    area = lc.check_goal(demo, lc.parse_usages('elevator, Stairs'), STAIRS, '1', '2', (3.5, 14.0), '1')
    assert area.id == STAIRS


def test_parse_usages():
    assert lc.parse_usages(None) == ('elevator',)
    assert lc.parse_usages(['Elevator', 'lift']) == ('elevator', 'lift')
    with pytest.raises(ValueError, match='empty'):
        lc.parse_usages(' , ')
    with pytest.raises(ValueError, match='list'):
        lc.parse_usages(3)


def test_ride_takes_its_time_and_arrives_inside_the_connector_on_the_target_level(demo):
    area = demo.areas[ELEVATOR]
    ride = lc.Ride(area, '2', start=100.0, ride_s=2.0, yaw=1.0)
    assert not ride.done(101.5)
    assert ride.elapsed(101.5) == pytest.approx(1.5)
    assert ride.done(102.0)
    a = ride.arrival()
    assert a.level == '2' and a.yaw == 1.0
    assert area.contains((a.x, a.y))
    with pytest.raises(ValueError, match='ride_s'):
        lc.Ride(area, '2', 0.0, float('nan'), 0.0)
