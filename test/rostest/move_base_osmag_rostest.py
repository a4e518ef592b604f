#!/usr/bin/env python3
"""rostest of the OsmagLayer inside move_base (move_base_osmag.test).  The map -> osmag transform is rotated
(x 1, y -0.5, yaw 0.1), so the layer renders the osmAG map in move_base's `map` frame through the static tf of
osmag_map_server.  The robot stands in the copy room (osmAG (12.5, 5.5)); a fake laser clears through the copy
room's walls (raytrace 4 m) and marks one obstacle 1 m south of the robot.

Every test SKIPS (JUnit <skipped>) when move_base or libosmag_costmap_layer.so is not available."""
import math
import os
import sys
import threading
import time
import unittest

import rospkg
import rospy
import rostest

PKG = 'osmag_llm'
TEST_NAME = 'move_base_osmag_rostest'
MAP_TO_OSMAG = (1.0, -0.5, 0.1)   # p_osmag = R(yaw) p_map + (x, y)
ROBOT_OSMAG = (12.5, 5.5)        # copy room
GOAL_OSMAG = (15.5, 5.5)         # storage room: reachable only through the corridor (D1-12, then D1-13)


def unavailable():
    """Why move_base + the OsmagLayer cannot run here ('' when they can)."""
    try:
        rospkg.RosPack().get_path('move_base')
    except rospkg.ResourceNotFound:
        return 'move_base is not installed (ros-planning/navigation): the OsmagLayer move_base test is skipped'
    try:
        rospkg.RosPack().get_path('global_planner')
    except rospkg.ResourceNotFound:
        return 'global_planner is not installed: the OsmagLayer move_base test is skipped'
    try:
        from catkin.find_in_workspaces import find_in_workspaces
        found = find_in_workspaces(search_dirs=['lib'], path='libosmag_costmap_layer.so', first_match_only=True)
    except ImportError:
        found = []
    if not found:
        return 'libosmag_costmap_layer.so is not built (costmap_2d was not found at configure time): skipped'
    return ''


def osmag_to_map(x, y):
    tx, ty, yaw = MAP_TO_OSMAG
    dx, dy = x - tx, y - ty
    c, s = math.cos(-yaw), math.sin(-yaw)
    return c * dx - s * dy, s * dx + c * dy


def map_to_osmag(x, y):
    tx, ty, yaw = MAP_TO_OSMAG
    c, s = math.cos(yaw), math.sin(yaw)
    return c * x - s * y + tx, s * x + c * y + ty


def seg_dist(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 <= 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / L2))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


class MoveBaseOsmagLayerTest(unittest.TestCase):
    reason = ''
    launch = None

    @classmethod
    def setUpClass(cls):
        cls.reason = unavailable()
        if cls.reason:
            return
        import tf2_ros
        from geometry_msgs.msg import TransformStamped
        from nav_msgs.msg import OccupancyGrid
        from osmag_llm.map import load_map
        cls.model = load_map(rospy.get_param('~osmag_file'))
        # localization stand-in: map -> odom (identity), odom -> base_link (the robot), base_link -> base_laser
        rx, ry = osmag_to_map(*ROBOT_OSMAG)
        tfs = []
        for parent, child, x, y, yaw in (('map', 'odom', 0.0, 0.0, 0.0), ('odom', 'base_link', rx, ry, 0.0),
                                         ('base_link', 'base_laser', 0.0, 0.0, 0.0)):
            t = TransformStamped()
            t.header.stamp = rospy.Time.now()
            t.header.frame_id, t.child_frame_id = parent, child
            t.transform.translation.x, t.transform.translation.y = x, y
            t.transform.translation.z = 0.2 if child == 'base_laser' else 0.0
            t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            tfs.append(t)
        cls.tf_pub = tf2_ros.StaticTransformBroadcaster()
        cls.tf_pub.sendTransform(tfs)
        cls.stop = threading.Event()
        cls.scan_thread = threading.Thread(target=cls._scan_loop)
        cls.scan_thread.daemon = True
        cls.scan_thread.start()
        cls.costmaps = []
        cls.lock = threading.Lock()
        rospy.Subscriber('move_base/global_costmap/costmap', OccupancyGrid, cls._on_costmap)
        import roslaunch
        cls.launch = roslaunch.scriptapi.ROSLaunch()
        cls.launch.start()
        cls.process = cls.launch.launch(roslaunch.core.Node('move_base', 'move_base', name='move_base',
                                                            output='screen'))

    @classmethod
    def tearDownClass(cls):
        if cls.launch is not None:
            cls.stop.set()
            cls.launch.stop()

    @classmethod
    def _on_costmap(cls, msg):
        with cls.lock:
            cls.costmaps.append(msg)
            del cls.costmaps[:-3]

    @classmethod
    def _scan_loop(cls):
        from sensor_msgs.msg import LaserScan
        pub = rospy.Publisher('/test_scan', LaserScan, queue_size=1)
        n = 360
        while not cls.stop.is_set() and not rospy.is_shutdown():
            s = LaserScan()
            s.header.stamp = rospy.Time.now()
            s.header.frame_id = 'base_laser'
            s.angle_min, s.angle_max = -math.pi, math.pi - 2 * math.pi / n
            s.angle_increment = 2 * math.pi / n
            s.range_min, s.range_max = 0.05, 10.0
            ranges = []
            for k in range(n):
                a = s.angle_min + k * s.angle_increment
                # 1 m south of the robot (the base_link yaw is 0 in map; south in osmag is yaw -pi/2 - 0.1 in map)
                south = -math.pi / 2 - MAP_TO_OSMAG[2]
                d = abs(math.atan2(math.sin(a - south), math.cos(a - south)))
                ranges.append(1.0 if d < math.radians(5) else 3.5)   # 3.5 m: past the walls, cleared, not marked
            s.ranges = ranges
            pub.publish(s)
            time.sleep(0.1)

    def setUp(self):
        if self.reason:
            self.skipTest(self.reason)
        from nav_msgs.srv import GetPlan
        from osmag_llm.srv import SetPassageState
        rospy.wait_for_service('move_base/make_plan', 90.0)
        self.make_plan = rospy.ServiceProxy('move_base/make_plan', GetPlan)
        self.set_passage = rospy.ServiceProxy('osmag/set_passage_state', SetPassageState)
        self.assertTrue(self.set_passage('D1-13', False).success)

    def plan(self, start_osmag, goal_osmag, want_path=True, timeout=30.0):
        """Path (osmag coordinates) of move_base/make_plan; retried until it is (non-)empty as wanted."""
        from geometry_msgs.msg import PoseStamped
        from nav_msgs.srv import GetPlanRequest

        def pose(p):
            q = PoseStamped()
            q.header.frame_id = 'map'
            q.pose.position.x, q.pose.position.y = osmag_to_map(*p)
            q.pose.orientation.w = 1.0
            return q
        deadline = time.time() + timeout
        while True:
            path = self.make_plan(GetPlanRequest(start=pose(start_osmag), goal=pose(goal_osmag), tolerance=0.0))
            pts = [map_to_osmag(p.pose.position.x, p.pose.position.y) for p in path.plan.poses]
            if bool(pts) == want_path or time.time() > deadline:
                return pts
            time.sleep(0.5)

    def area_name(self, p):
        a = self.model.area_at(p, level='1')
        return a.name if a is not None else None

    def test_1_make_plan_goes_through_the_passages(self):
        pts = self.plan(ROBOT_OSMAG, GOAL_OSMAG)
        self.assertGreater(len(pts), 10, 'move_base/make_plan found no path copy room -> storage room')
        length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))
        self.assertGreater(length, 6.0, 'the 3 m straight line through the wall is not a path')
        doors = {p.name: p for p in self.model.passages_on_level('1')}
        for name in ('D1-12', 'D1-13'):
            d = doors[name]
            self.assertTrue(any(seg_dist(q, d.a, d.b) < 0.3 for q in pts), 'the path does not pass %s' % name)
        # every change of area along the path happens at a passage joining the two areas
        crossings = 0
        for a, b in zip(pts, pts[1:]):
            na, nb = self.area_name(a), self.area_name(b)
            if na == nb:
                continue
            crossings += 1
            mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
            ok = [p.name for p in doors.values() if seg_dist(mid, p.a, p.b) < 0.35 and p.from_area and p.to_area and
                  {self.model.areas[p.from_area].name, self.model.areas[p.to_area].name} >= {na, nb} - {None}]
            self.assertTrue(ok, 'the path goes from %s to %s at (%.2f, %.2f), not through a passage'
                            % (na, nb, mid[0], mid[1]))
        self.assertGreaterEqual(crossings, 2)
        rospy.loginfo('move_base_osmag: copy room -> storage room: %d poses, %.2f m, %d area changes, all at '
                      'passages', len(pts), length, crossings)

    def test_2_closed_passage_blocks_the_plan(self):
        res = self.set_passage('D1-13', True)
        self.assertTrue(res.success, res.message)
        pts = self.plan(ROBOT_OSMAG, GOAL_OSMAG, want_path=False)
        self.assertEqual(pts, [], 'a path into the storage room although its only door D1-13 is closed')
        self.assertTrue(self.set_passage('D1-13', False).success)
        pts = self.plan(ROBOT_OSMAG, GOAL_OSMAG, want_path=True)
        self.assertGreater(len(pts), 10, 'no path after D1-13 reopened')

    def test_3_walls_stay_after_the_obstacle_layer_reports_bounds(self):
        # wait for costmaps published after the laser has cleared through the walls for a while
        time.sleep(3.0)
        deadline = time.time() + 20.0
        grid = None
        while time.time() < deadline:
            with self.lock:
                grid = self.costmaps[-1] if self.costmaps else None
            if grid is not None and self._cell(grid, self._south()) == 100:
                break
            time.sleep(0.5)
        self.assertIsNotNone(grid, 'nothing on move_base/global_costmap/costmap')
        self.assertEqual(self._cell(grid, self._south()), 100,
                         'the laser obstacle 1 m south of the robot is not in the costmap (obstacle layer idle?)')
        # copy room walls x = 11 and x = 14 (osmAG) 1.5 m from the robot: inside every clearing ray (3.5 m)
        for wx in (11.0, 14.0):
            for wy in (4.0, 5.5, 7.0):
                self.assertEqual(self._cell(grid, (wx, wy)), 100, 'wall (%.1f, %.1f) lost' % (wx, wy))
        # the lobby / storage room beyond are free or inflated, never unknown: the layer rendered them
        self.assertEqual(self._cell(grid, (9.5, 5.5)), 0)
        self.assertEqual(self._cell(grid, (15.5, 5.5)), 0)
        # inflation ran: a cell 0.3 m from a wall is neither free nor lethal
        self.assertTrue(0 < self._cell(grid, (11.35, 6.5)) < 100)
        # outside the building: unknown (track_unknown_space)
        self.assertEqual(self._cell(grid, (25.0, 0.5)), -1)

    @staticmethod
    def _south():
        rx, ry = ROBOT_OSMAG
        return rx, ry - 1.0

    @staticmethod
    def _cell(grid, p_osmag):
        x, y = osmag_to_map(*p_osmag)
        info = grid.info
        i = int(math.floor((x - info.origin.position.x) / info.resolution))
        j = int(math.floor((y - info.origin.position.y) / info.resolution))
        if not (0 <= i < info.width and 0 <= j < info.height):
            return None
        return grid.data[j * info.width + i]


def write_skipped(reason):
    """rosunit's XML has no skips: write the JUnit file rostest expects, every case <skipped>."""
    import rosunit
    from xml.sax.saxutils import quoteattr
    path = None
    for arg in sys.argv:
        if arg.startswith('--gtest_output=xml:'):
            path = arg[len('--gtest_output=xml:'):]
    path = path or rosunit.xml_results_file(PKG, TEST_NAME)
    names = sorted(n for n in dir(MoveBaseOsmagLayerTest) if n.startswith('test_'))
    cases = ''.join('<testcase classname="%s.MoveBaseOsmagLayerTest" name="%s" time="0.0"><skipped message=%s/>'
                    '</testcase>' % (PKG, n, quoteattr(reason)) for n in names)
    d = os.path.dirname(path)
    if d and not os.path.isdir(d):
        os.makedirs(d)
    with open(path, 'w') as f:
        f.write('<?xml version="1.0" encoding="utf-8"?>\n<testsuite name="%s" tests="%d" errors="0" failures="0" '
                'skipped="%d" time="0.0">%s</testsuite>\n' % (TEST_NAME, len(names), len(names), cases))
    print('[SKIPPED] %s: %s' % (TEST_NAME, reason))


if __name__ == '__main__':
    rospy.init_node(TEST_NAME)
    why = unavailable()
    if why:
        write_skipped(why)
    else:
        rostest.rosrun(PKG, TEST_NAME, MoveBaseOsmagLayerTest)
