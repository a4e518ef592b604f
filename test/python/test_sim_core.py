"""The simulator's ROS-free core: walls with passage gaps, ray casting, visibility (FOV, range, walls, open and
closed passages), the rendered depth under a visible box, the base and head kinematics, world files, and the demo
world's cases (an object never mapped, an object that moved).  Runs under the ROS python and Python 3.8."""
import math
import os

import numpy as np
import pytest

from osmag_llm.map import load_map
from osmag_llm.sim import (HeadGeometry, Intrinsics, SimParams, Simulator, Transform2D, VisibilityParams,
                           WorldError, build_world, camera_pose, level_walls, load_world, raycast, segment_blocked,
                           visible_objects)
from osmag_llm.sim.robot import BaseLimits, DiffDriveBase, PanTiltHead
from osmag_llm.map.walls import distance_to_walls

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
TWO_ROOMS = os.path.join(REPO, 'test', 'data', 'maps', 'two_rooms.osm')     # room_a x 0..5, room_b x 5..10,
DEMO_MAP = os.path.join(REPO, 'maps', 'demo_building.osm')                  # y 0..4; door x = 5, y 1..2
DEMO_WORLD = os.path.join(REPO, 'config', 'sim', 'worlds', 'demo_building.yaml')


@pytest.fixture(scope='module')
def two_rooms():
    return load_map(TWO_ROOMS)


@pytest.fixture(scope='module')
def demo_world():
    return load_world(DEMO_WORLD)


def world_with(m, objects, robot=(1.0, 1.5, 0.0)):
    spec = {'map_objects': False, 'robot': {'x': robot[0], 'y': robot[1], 'yaw': robot[2], 'level': '1'},
            'add': objects}
    return build_world(m, spec)


def level_camera(x, y, yaw, z=1.1):
    """A level camera (no tilt) at (x, y, z) looking along yaw."""
    return camera_pose(x, y, yaw, 0.0, 0.0, HeadGeometry(pan_z=z, tilt_z=0.0, camera_x=0.0))


# ------------------------------------------------------------------------------------------------ walls
def test_walls_have_a_gap_exactly_at_the_open_passage(two_rooms):
    walls = level_walls(two_rooms, '1')
    on_door_line = [w for w in walls if abs(w[0] - 5) < 1e-3 and abs(w[2] - 5) < 1e-3]
    covered = sorted(tuple(sorted((w[1], w[3]))) for w in on_door_line)
    # the wall x = 5 covers y 0..1 and 2..4, not the door 1..2
    assert any(lo < 0.01 and abs(hi - 1.0) < 0.01 for lo, hi in covered)
    assert any(abs(lo - 2.0) < 0.01 and hi > 3.99 for lo, hi in covered)
    assert not any(lo < 1.5 < hi for lo, hi in covered)


def test_shared_edges_appear_once_and_closed_passage_is_a_wall(two_rooms):
    walls = level_walls(two_rooms, '1')
    keys = [tuple(sorted(((round(w[0], 3), round(w[1], 3)), (round(w[2], 3), round(w[3], 3))))) for w in walls]
    assert len(keys) == len(set(keys))
    closed = level_walls(two_rooms, '1', closed=['-103'])
    assert segment_blocked(closed, (4.0, 1.5), (6.0, 1.5))
    assert not segment_blocked(walls, (4.0, 1.5), (6.0, 1.5))
    by_name = level_walls(two_rooms, '1', closed=['door_ab'])
    assert segment_blocked(by_name, (4.0, 1.5), (6.0, 1.5))


def test_raycast_and_distances(two_rooms):
    walls = level_walls(two_rooms, '1')
    r = raycast(walls, (1.0, 1.5), [0.0, math.pi, math.pi / 2, -math.pi / 2], 50.0)
    # east: through the door (y = 1.5) to room_b's far wall at x = 10
    assert r == pytest.approx([9.0, 1.0, 2.5, 1.5], abs=1e-6)
    r = raycast(walls, (1.0, 3.0), [0.0], 50.0)
    assert r[0] == pytest.approx(4.0)          # the wall x = 5 above the door
    assert raycast(walls, (1.0, 1.5), [0.0], 3.0)[0] == 3.0
    assert distance_to_walls(walls, (1.0, 1.5)) == pytest.approx(1.0)
    assert segment_blocked(walls, (1.0, 3.0), (8.0, 3.0))
    # the last metres of a sight line are not tested (an object against a wall)
    assert not segment_blocked(walls, (1.0, 3.0), (5.05, 3.0), end_margin=0.1)


# ------------------------------------------------------------------------------------------------ visibility
def test_visible_in_fov_not_outside_or_behind(two_rooms):
    w = world_with(two_rooms, [{'id': 'ahead', 'label': 'cup', 'x': 3.0, 'y': 1.5, 'z': 1.1},
                               {'id': 'side', 'label': 'cup', 'x': 1.0, 'y': 3.5, 'z': 1.1},
                               {'id': 'behind', 'label': 'cup', 'x': 0.3, 'y': 1.5, 'z': 1.1}])
    pos, R = level_camera(1.0, 1.5, 0.0)
    intr = Intrinsics.from_fov(320, 240, 1.0)
    seen = visible_objects(w.objects, w.walls('1'), pos, R, intr)
    assert [s.obj.id for s in seen] == ['ahead']
    s = seen[0]
    x, y, bw, bh = s.box
    assert x <= 160 <= x + bw and y <= 120 <= y + bh            # centred
    assert s.depth == pytest.approx(2.0) and s.distance == pytest.approx(2.0)
    # turned towards the side object, the first one leaves the field of view
    pos, R = level_camera(1.0, 1.5, math.pi / 2)
    assert [s.obj.id for s in visible_objects(w.objects, w.walls('1'), pos, R, intr)] == ['side']


def test_field_of_view_edge(two_rooms):
    intr = Intrinsics.from_fov(320, 240, 1.0)
    inside = math.tan(0.45) * 2.0
    outside = math.tan(0.55) * 2.0
    w = world_with(two_rooms, [{'id': 'in', 'label': 'a', 'x': 3.0, 'y': 1.5 + inside, 'z': 1.1, 'size': 0.05},
                               {'id': 'out', 'label': 'b', 'x': 3.0, 'y': 1.5 - outside, 'z': 1.1, 'size': 0.05}])
    pos, R = level_camera(1.0, 1.5, 0.0)
    assert [s.obj.id for s in visible_objects(w.objects, w.walls('1'), pos, R, intr)] == ['in']


def test_max_range_and_tiny_boxes(two_rooms):
    w = world_with(two_rooms, [{'id': 'far', 'label': 'cup', 'x': 9.5, 'y': 1.5, 'z': 1.1, 'size': 0.3}])
    pos, R = level_camera(1.0, 1.5, 0.0)
    intr = Intrinsics.from_fov(320, 240, 1.0)
    assert visible_objects(w.objects, w.walls('1'), pos, R, intr, VisibilityParams(max_range=6.0)) == []
    seen = visible_objects(w.objects, w.walls('1'), pos, R, intr, VisibilityParams(max_range=10.0))
    assert [s.obj.id for s in seen] == ['far']               # through the open door
    assert visible_objects(w.objects, w.walls('1'), pos, R, intr, VisibilityParams(max_range=10.0,
                                                                                   min_box_px=40)) == []


def test_occluded_by_a_wall_visible_through_the_open_passage(two_rooms):
    w = world_with(two_rooms, [{'id': 'through_door', 'label': 'cup', 'x': 7.0, 'y': 1.5, 'z': 1.1},
                               {'id': 'behind_wall', 'label': 'cup', 'x': 7.0, 'y': 3.2, 'z': 1.1}])
    intr = Intrinsics.from_fov(320, 240, 1.4)
    pos, R = level_camera(2.0, 1.5, 0.0)
    ids = [s.obj.id for s in visible_objects(w.objects, w.walls('1'), pos, R, intr)]
    assert ids == ['through_door']                           # (7, 3.2) is in the view, but the wall hides it
    # door shut: nothing
    assert visible_objects(w.objects, w.walls('1', closed=['-103']), pos, R, intr) == []
    # from inside room_b both are seen
    pos, R = level_camera(8.5, 2.3, math.pi)
    ids = sorted(s.obj.id for s in visible_objects(w.objects, w.walls('1'), pos, R, intr))
    assert ids == ['behind_wall', 'through_door']


def test_object_on_another_level_is_not_seen(demo_world):
    sim = Simulator(demo_world)
    cup = demo_world.find('measuring_cup')
    assert cup.level == '1'
    assert all(o.level == sim.level for o in sim.objects())
    assert sim.set_level('2') and cup not in sim.objects()
    assert not sim.set_level('7')


def test_rendered_depth_under_a_visible_box_is_the_object_depth(two_rooms):
    w = world_with(two_rooms, [{'id': 'cup', 'label': 'cup', 'x': 3.0, 'y': 1.8, 'z': 0.8, 'size': 0.2}],
                   robot=(1.0, 1.5, 0.0))
    sim = Simulator(w, SimParams(initial_tilt=0.2))
    pos, R = sim.camera_pose()
    rgb, depth = sim.render((pos, R))
    assert rgb.shape == (240, 320, 3) and rgb.dtype == np.uint8
    assert depth.shape == (240, 320) and depth.dtype == np.float32
    seen = sim.visible(pos, R)
    assert len(seen) == 1
    x, y, bw, bh = seen[0].box
    patch = depth[y + bh // 4:y + 3 * bh // 4, x + bw // 4:x + 3 * bw // 4]
    assert np.nanmedian(patch) == pytest.approx(seen[0].depth, abs=1e-4)
    # deprojecting the box centre at that depth gives the object centre back (what detection_server does)
    intr = sim.intr
    u, v = x + bw / 2.0, y + bh / 2.0
    z = float(np.nanmedian(patch))
    p_cam = np.array([(u - intr.fx * 0 - intr.cx) * z / intr.fx, (v - intr.cy) * z / intr.fy, z])
    p_world = pos + R @ p_cam
    assert np.linalg.norm(p_world - np.array([3.0, 1.8, 0.8])) < 0.05
    # walls, floor and ceiling have depth; through the door room_b's far wall is 9 m away, beyond max_depth: NaN
    assert np.isfinite(depth).mean() > 0.8
    assert np.isnan(depth[100, 160]) or depth[100, 160] > 7.5


def test_camera_pose_pan_and_tilt():
    head = HeadGeometry(pan_z=1.0, tilt_z=0.1, camera_x=0.05)
    pos, R = camera_pose(0.0, 0.0, 0.0, 0.0, 0.0, head)
    assert pos == pytest.approx([0.05, 0.0, 1.1])
    assert R[:, 2] == pytest.approx([1.0, 0.0, 0.0])          # optical z looks forward
    assert R[:, 0] == pytest.approx([0.0, -1.0, 0.0])         # x right
    _, R = camera_pose(0.0, 0.0, 0.0, math.pi / 2, 0.0, head)
    assert R[:, 2] == pytest.approx([0.0, 1.0, 0.0], abs=1e-9)    # pan left
    _, R = camera_pose(0.0, 0.0, 0.0, 0.0, 0.5, head)
    assert R[2, 2] == pytest.approx(-math.sin(0.5))           # positive tilt looks down
    pos, _ = camera_pose(2.0, 1.0, math.pi, 0.0, 0.0, head)
    assert pos == pytest.approx([1.95, 1.0, 1.1])


# ------------------------------------------------------------------------------------------------ kinematics
def test_diff_drive_straight_arc_timeout_and_acceleration():
    b = DiffDriveBase(0.0, 0.0, 0.0, BaseLimits(max_w=2.0, max_acc_v=0.0, max_acc_w=0.0, collide=False,
                                                cmd_timeout=100))
    b.command(0.5, 0.0, 0.0)
    for k in range(10):
        b.step(0.1, 0.1 * (k + 1))
    assert (b.x, b.y) == pytest.approx((0.5, 0.0))
    # turn in place a quarter
    b.command(0.0, math.pi / 2, 1.0)
    for k in range(10):
        b.step(0.1, 1.0 + 0.1 * (k + 1))
    assert b.yaw == pytest.approx(math.pi / 2) and (b.x, b.y) == pytest.approx((0.5, 0.0))
    # a half circle of radius 1 (v = 1, w = 1) ends 2 m to the side
    b = DiffDriveBase(0.0, 0.0, 0.0, BaseLimits(max_acc_v=0.0, max_acc_w=0.0, collide=False, cmd_timeout=100))
    b.command(1.0, 1.0, 0.0)
    for k in range(100):
        b.step(math.pi / 100, math.pi / 100 * (k + 1))
    assert (b.x, b.y) == pytest.approx((0.0, 2.0), abs=1e-6)
    assert b.distance == pytest.approx(math.pi, rel=1e-3)      # sum of chords
    # no command for longer than cmd_timeout: stops
    b = DiffDriveBase(0.0, 0.0, 0.0, BaseLimits(max_acc_v=0.0, cmd_timeout=0.5, collide=False))
    b.command(1.0, 0.0, 0.0)
    for k in range(20):
        b.step(0.1, 0.1 * (k + 1))
    assert b.x == pytest.approx(0.5, abs=0.11) and b.v == 0.0
    # acceleration limit: 1 m/s^2 from rest reaches 0.5 m/s after 0.5 s
    b = DiffDriveBase(0.0, 0.0, 0.0, BaseLimits(max_acc_v=1.0, collide=False))
    b.command(2.0, 0.0, 0.0)                                   # clamped to max_v 1.0
    for k in range(5):
        b.step(0.1, 0.1 * (k + 1))
    assert b.v == pytest.approx(0.5)


def test_base_stops_at_walls_but_can_turn_and_back_off(two_rooms):
    walls = level_walls(two_rooms, '1')
    b = DiffDriveBase(4.0, 3.0, 0.0, BaseLimits(max_acc_v=0.0, radius=0.25, cmd_timeout=100))
    b.command(1.0, 0.0, 0.0)
    for k in range(30):
        b.step(0.05, 0.05 * (k + 1), walls)
    assert 4.65 < b.x < 4.76 and b.bumps > 0                   # stopped 0.25 m before x = 5
    b.command(-0.5, 0.0, 2.0)
    x0 = b.x
    b.step(0.1, 2.1, walls)
    assert b.x < x0                                          # backing off is allowed
    # through the door (y 1..2) it passes
    b = DiffDriveBase(4.0, 1.5, 0.0, BaseLimits(max_acc_v=0.0, radius=0.25, cmd_timeout=100))
    b.command(1.0, 0.0, 0.0)
    for k in range(40):
        b.step(0.05, 0.05 * (k + 1), walls)
    assert b.x > 5.9 and b.bumps == 0


def test_head_moves_at_bounded_velocity_and_clamps():
    h = PanTiltHead(max_velocity=1.0)
    assert h.command(['head_pan_joint', 'head_tilt_joint', 'torso_lift_joint'], [0.5, 3.0, 0.1], 0.0) == \
        ['torso_lift_joint']
    for _ in range(3):
        h.step(0.1)
    assert h.pan == pytest.approx(0.3)
    st = h.state()
    assert st['head_pan_joint'][1] == pytest.approx(1.0)
    for _ in range(20):
        h.step(0.1)
    assert h.pan == pytest.approx(0.5) and h.tilt == pytest.approx(1.45)      # tilt clamped to its limit
    assert h.state()['head_pan_joint'][1] == 0.0
    # a trajectory point 2 s away moves slower than max_velocity
    h.command(['head_pan_joint'], [-0.5], 2.0)
    h.step(0.5)
    assert h.pan == pytest.approx(0.25)


def test_transform2d_round_trip():
    t = Transform2D(3.0, -1.0, 0.7)
    x, y, yaw = t.apply_pose(1.0, 2.0, 0.2)
    bx, by, byaw = t.inverse().apply_pose(x, y, yaw)
    assert (bx, by, byaw) == pytest.approx((1.0, 2.0, 0.2))


# ------------------------------------------------------------------------------------------------ world files
def test_world_file_add_move_remove_and_errors(two_rooms, tmp_path):
    demo = load_map(DEMO_MAP)
    spec = {'robot': {'x': 8, 'y': 10}, 'add': [{'label': 'measuring cup', 'x': 16.0, 'y': 15.0}],
            'move': [{'label': 'kettle', 'room': 'kitchen', 'x': 11.5, 'y': 17.4}],
            'remove': [{'label': 'vacuum cleaner'}]}
    w = build_world(demo, spec)
    mapped = sum(1 for s in demo.semantic_nodes.values() if s.kind == 'object')
    assert len(w.objects) == mapped                            # +1 added, -1 removed
    cup = [o for o in w.objects if o.label == 'measuring cup'][0]
    assert cup.source == 'added' and cup.room == 'kitchen' and cup.level == '1'
    assert cup.z == pytest.approx(cup.size[2] / 2)
    kettle = [o for o in w.objects if o.label == 'kettle'][0]
    assert kettle.source == 'moved' and kettle.room == 'pantry'
    assert not [o for o in w.objects if o.label == 'vacuum cleaner']
    with pytest.raises(WorldError, match=r'move\[0\]: 2 mapped objects'):
        build_world(demo, {'move': [{'label': 'chair', 'room': 'meeting room', 'x': 0, 'y': 0}]})
    with pytest.raises(WorldError, match=r'remove\[0\]: no mapped objects'):
        build_world(demo, {'remove': [{'label': 'unicorn'}]})
    with pytest.raises(WorldError, match=r'add\[0\]: missing .x.'):
        build_world(demo, {'add': [{'label': 'cup', 'y': 1}]})
    with pytest.raises(WorldError, match='robot level'):
        build_world(demo, {'robot': {'level': '9'}})
    bad = tmp_path / 'bad.yaml'
    bad.write_text('map: [unclosed\n')
    with pytest.raises(WorldError, match='bad.yaml: not valid YAML'):
        load_world(str(bad))
    with pytest.raises(WorldError, match='no map'):
        load_world(str(tmp_path / 'none.yaml') if False else '')
    good = tmp_path / 'w.yaml'
    good.write_text('map_objects: false\nadd:\n  - {label: cup, x: 1, y: 1.5}\n')
    w = load_world(str(good), TWO_ROOMS)
    assert [o.label for o in w.objects] == ['cup'] and w.source == str(good)


def test_obstacles_are_walls(two_rooms):
    w = build_world(two_rooms, {'map_objects': False, 'obstacles': [{'x': 2.5, 'y': 1.5, 'size': [0.4, 0.4]}]})
    walls = w.walls('1')
    assert segment_blocked(walls, (1.0, 1.5), (4.0, 1.5))
    assert raycast(walls, (1.0, 1.5), [0.0], 20.0)[0] == pytest.approx(1.3)


# ------------------------------------------------------------------------------------------------ demo world
def _view_from(sim, x, y, yaw, pan, tilt=0.2):
    sim.base.teleport(x, y, yaw)
    return set(s.obj.id for s in sim.visible(*sim.camera_pose(pan=pan, tilt=tilt)))


def test_demo_world_unmapped_cup_and_moved_kettle(demo_world):
    sim = Simulator(demo_world)
    m = demo_world.osm_map
    assert not [s for s in m.semantic_nodes.values() if 'measuring' in s.label]      # never mapped
    # the kitchen's first viewpoint (14.8, 12.5, yaw 0.70) sees the cup straight ahead
    assert 'measuring_cup' in _view_from(sim, 14.8, 12.5, 0.70, 0.0)
    # the kettle is not where the map says: no pan from the kitchen sees it, the pantry viewpoint does
    kettle = [o for o in demo_world.objects if o.label == 'kettle'][0]
    for x, y, yaw in ((15.73, 14.14, 0.26), (14.8, 12.5, 0.70), (15.5, 15.5, 1.57)):
        for pan in (0.0, 0.785, -0.785, 1.57, -1.57):
            assert kettle.id not in _view_from(sim, x, y, yaw, pan)
    assert kettle.id in _view_from(sim, 12.3, 15.3, 1.71, 0.0)


def test_docs_list_every_parameter():
    import yaml
    with open(os.path.join(REPO, 'config', 'sim', 'sim.yaml')) as f:
        y = yaml.safe_load(f)
    doc = open(os.path.join(REPO, 'docs', 'simulator.md')).read()
    names = ['world_file', 'osmag_file', 'level', 'start', 'map_to_osmag', 'level_topic', 'closed_passages_topic']
    for k, v in y.items():
        names.extend(['%s/%s' % (k, kk) for kk in v] if isinstance(v, dict) else [k])
    assert [n for n in names if '`~%s`' % n not in doc] == []


def test_sim_yaml_matches_the_defaults():
    import yaml
    with open(os.path.join(REPO, 'config', 'sim', 'sim.yaml')) as f:
        y = yaml.safe_load(f)
    d = SimParams()
    assert (y['camera']['width'], y['camera']['height'], y['camera']['hfov']) == (d.width, d.height, d.hfov)
    assert y['camera']['max_depth'] == d.max_depth and y['camera']['ceiling'] == d.ceiling
    assert y['head']['max_velocity'] == d.head_max_velocity
    assert tuple(y['head']['pan_limits']) == d.pan_limits and tuple(y['head']['tilt_limits']) == d.tilt_limits
    for k in ('pan_x', 'pan_z', 'tilt_x', 'tilt_z', 'camera_x'):
        assert y['head'][k] == getattr(d.head, k), k
    for k in ('max_v', 'max_w', 'max_acc_v', 'max_acc_w', 'cmd_timeout', 'radius', 'collide'):
        assert y['base'][k] == getattr(d.base, k), k
    for k in ('max_range', 'min_range', 'min_box_px', 'wall_margin'):
        assert y['visibility'][k] == getattr(d.visibility, k), k
    # the head height matches detection_server's (its trajectory head computes tilts from it)
    with open(os.path.join(REPO, 'config', 'detection.yaml')) as f:
        det = yaml.safe_load(f)
    assert d.head.head_height == pytest.approx(det['head']['head_height'])
    assert y['head']['command_topic'] == det['head']['command_topic']
    assert y['camera']['rgb_topic'] == det['camera']['rgb_topic']
    assert y['camera']['depth_topic'] == det['camera']['depth_topic']
    assert y['camera']['camera_info_topic'] == det['camera']['camera_info_topic']
