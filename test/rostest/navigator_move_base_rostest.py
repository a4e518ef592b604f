#!/usr/bin/env python3
"""rostest of the OsmagGlobalPlanner nav_core plugin inside move_base (navigator_move_base.test). Starts move_base
itself; every test SKIPS when move_base or the plugin library is not available."""
import math
import os
import sys
import threading
import unittest

import rospkg
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan, GetPlanRequest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from navigator_common import Robot  # noqa: E402

PKG = 'osmag_llm'


def unavailable():
    """Why move_base + the plugin cannot run here ('' when they can)."""
    try:
        rospkg.RosPack().get_path('move_base')
    except rospkg.ResourceNotFound:
        return 'move_base is not installed (ros-planning/navigation): the nav_core plugin test is skipped'
    try:
        from catkin.find_in_workspaces import find_in_workspaces
        found = find_in_workspaces(search_dirs=['lib'], path='libosmag_global_planner.so', first_match_only=True)
    except ImportError:
        found = []
    if not found:
        return 'libosmag_global_planner.so is not built (nav_core was not found at configure time): skipped'
    return ''


def pose(x, y, frame='osmag'):
    p = PoseStamped()
    p.header.frame_id = frame
    p.pose.position.x, p.pose.position.y = x, y
    p.pose.orientation.w = 1.0
    return p


class MoveBasePluginTest(unittest.TestCase):
    launch = None
    reason = ''

    @classmethod
    def setUpClass(cls):
        rospy.init_node('navigator_move_base_rostest')
        cls.reason = unavailable()
        if cls.reason:
            return
        import roslaunch
        cls.launch = roslaunch.scriptapi.ROSLaunch()
        cls.launch.start()
        cls.process = cls.launch.launch(roslaunch.core.Node('move_base', 'move_base', name='move_base',
                                                            output='screen'))
        cls.plans = []
        cls.lock = threading.Lock()
        rospy.Subscriber('move_base/OsmagGlobalPlanner/plan', Path, cls._on_plan)
        cls.robot = Robot()
        cls.robot.wait_ready(timeout=40.0)

    @classmethod
    def _on_plan(cls, msg):
        with cls.lock:
            cls.plans.append(msg)

    @classmethod
    def tearDownClass(cls):
        if cls.launch is not None:
            cls.launch.stop()

    def setUp(self):
        if self.reason:
            self.skipTest(self.reason)

    def test_1_make_plan_goes_through_the_doors(self):
        rospy.wait_for_service('move_base/make_plan', 30.0)
        make_plan = rospy.ServiceProxy('move_base/make_plan', GetPlan)
        deadline = rospy.Time.now() + rospy.Duration(20.0)
        path = []
        while rospy.Time.now() < deadline and not path:   # the static layer may not have the map yet
            path = make_plan(GetPlanRequest(start=pose(12.45, 6.0), goal=pose(13.0, 13.3), tolerance=0.0)).plan.poses
            if not path:
                rospy.sleep(0.5)
        self.assertGreater(len(path), 2, 'move_base/make_plan returned no path')
        pts = [(p.pose.position.x, p.pose.position.y) for p in path]

        def near(x, y, r):
            # the shortcut path is a polyline: check its segments, not only its vertices
            for (ax, ay), (bx, by) in zip(pts, pts[1:]):
                dx, dy = bx - ax, by - ay
                t = max(0.0, min(1.0, ((x - ax) * dx + (y - ay) * dy) / max(1e-12, dx * dx + dy * dy)))
                if math.hypot(ax + t * dx - x, ay + t * dy - y) <= r:
                    return True
            return False
        self.assertTrue(near(12.45, 9.0, 0.45), 'not through D1-12 (copy room door)')
        self.assertTrue(near(15.45, 11.0, 0.45), 'not through D1-04 (kitchen door)')
        # dense whatever the shortcut: no gap longer than the costmap resolution (0.05 m)
        gaps = [math.hypot(bx - ax, by - ay) for (ax, ay), (bx, by) in zip(pts, pts[1:])]
        self.assertLess(max(gaps), 0.05 + 1e-6, 'a plan gap of %.2f m' % max(gaps))
        # start and goal in the map frame (map -> osmag: x 1.0, y -0.5, yaw 0.05) are transformed, not refused
        c, s = math.cos(0.05), math.sin(0.05)

        def in_map(x, y):
            return pose(c * x - s * y + 1.0, s * x + c * y - 0.5, frame='map')
        path_m = make_plan(GetPlanRequest(start=in_map(12.45, 6.0), goal=in_map(13.0, 13.3), tolerance=0.0)).plan
        self.assertGreater(len(path_m.poses), 2, 'no plan for poses in the map frame')
        last = path_m.poses[-1].pose.position
        self.assertEqual('osmag', path_m.poses[-1].header.frame_id)  # move_base leaves the Path header empty
        self.assertLess(math.hypot(last.x - 13.0, last.y - 13.3), 0.1)
        rospy.sleep(0.5)
        with self.lock:
            self.assertGreater(len(self.plans), 0, 'the plugin did not publish its plan: not the planner in use')

    def test_2_goal_reached_with_the_plugin(self):
        r = self.robot
        r.send(13.0, 13.3, 0.0)
        state, text = r.wait(60.0)
        self.assertEqual(GoalStatus.SUCCEEDED, state, text)
        p = r.pose()
        self.assertLess(math.hypot(p[0] - 13.0, p[1] - 13.3), 0.35)
        self.assertTrue(r.passed_near(15.45, 11.0, 0.6), 'did not enter the kitchen through D1-04')


def write_skipped(reason, test_name='navigator_move_base_rostest'):
    """rosunit's XML has no skips: write the JUnit file rostest expects, every case <skipped>."""
    import rosunit
    from xml.sax.saxutils import quoteattr
    path = None
    for arg in sys.argv:
        if arg.startswith('--gtest_output=xml:'):
            path = arg[len('--gtest_output=xml:'):]
    path = path or rosunit.xml_results_file(PKG, test_name)
    names = sorted(n for n in dir(MoveBasePluginTest) if n.startswith('test_'))
    cases = ''.join('<testcase classname="%s.MoveBasePluginTest" name="%s" time="0.0"><skipped message=%s/>'
                    '</testcase>' % (PKG, n, quoteattr(reason)) for n in names)
    with open(path, 'w') as f:
        f.write('<?xml version="1.0" encoding="utf-8"?>\n<testsuite name="%s" tests="%d" errors="0" failures="0" '
                'skipped="%d" time="0.0">%s</testsuite>\n' % (test_name, len(names), len(names), cases))
    print('[SKIPPED] %s: %s' % (test_name, reason))


if __name__ == '__main__':
    why = unavailable()
    if why:
        write_skipped(why)
        sys.exit(0)
    rostest.rosrun(PKG, 'navigator_move_base_rostest', MoveBasePluginTest)
