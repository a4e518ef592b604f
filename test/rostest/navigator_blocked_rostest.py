#!/usr/bin/env python3
"""rostest of osmag_navigator with obstacle clouds (navigator_blocked.test): blocking the kitchen-lounge door mid-run
makes it replan through the corridor and arrive; blocking both ways makes it abort with the reason."""
import math
import os
import sys
import threading
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from sensor_msgs.msg import PointCloud2
from std_srvs.srv import Empty

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from navigator_common import Robot, wall_cloud  # noqa: E402

PKG = 'osmag_llm'
# demo map, level 1 (osmag frame): kitchen x 11..17 y 11..18, lounge x 17..24 y 11..18, corridor y 9..11;
# D1-06 kitchen-lounge (17, 11.6)-(17, 12.5); D1-04 kitchen-corridor (15, 11)-(15.9, 11);
# D1-07 lounge-corridor (19, 11)-(20.6, 11). Test sensors: a at (16, 12, 1) in the kitchen, b at (19.8, 10, 1).
SENSOR_A = (16.0, 12.0, 1.0)
SENSOR_B = (19.8, 10.0, 1.0)
LOUNGE = (21.0, 14.5, 0.0)
KITCHEN = (13.0, 13.3, 3.1416)


class Blocker:
    """Publishes wall clouds at 5 Hz while active."""

    def __init__(self):
        self.pub_a = rospy.Publisher('test/cloud_a', PointCloud2, queue_size=2)
        self.pub_b = rospy.Publisher('test/cloud_b', PointCloud2, queue_size=2)
        self.walls = []
        self.lock = threading.Lock()
        self.timer = rospy.Timer(rospy.Duration(0.2), self._tick)

    def set(self, walls):
        with self.lock:
            self.walls = list(walls)

    def _tick(self, _):
        with self.lock:
            walls = list(self.walls)
        for which, seg in walls:
            if which == 'a':
                self.pub_a.publish(wall_cloud('test_sensor_a', SENSOR_A, *seg))
            else:
                self.pub_b.publish(wall_cloud('test_sensor_b', SENSOR_B, *seg))


DOOR_06 = ('a', (16.85, 11.3, 16.85, 12.8))   # across the kitchen side of D1-06
DOOR_07 = ('b', (18.7, 10.85, 20.9, 10.85))   # across the corridor side of D1-07


class NavigatorBlockedTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('navigator_blocked_rostest')
        cls.robot = Robot()
        cls.robot.wait_ready()
        cls.blocker = Blocker()
        rospy.wait_for_service('osmag_navigator/clear_obstacles', 10.0)
        cls.clear = rospy.ServiceProxy('osmag_navigator/clear_obstacles', Empty)

    def test_1_blocked_door_mid_run_replans_and_arrives(self):
        r = self.robot
        r.send(*LOUNGE)
        # the shortest way is the kitchen-lounge door D1-06; block it when the robot is on its way there
        deadline = rospy.Time.now() + rospy.Duration(15.0)
        while rospy.Time.now() < deadline:
            p = r.pose()
            if p and math.hypot(p[0] - 17.0, p[1] - 12.05) < 2.6:
                break
            rospy.sleep(0.05)
        plans_before = r.plans
        self.assertGreaterEqual(plans_before, 1)
        self.blocker.set([DOOR_06])
        state, text = r.wait(40.0)
        self.blocker.set([])
        self.assertEqual(GoalStatus.SUCCEEDED, state, text)
        self.assertGreater(r.plans, plans_before, 'no new plan after the door was blocked')
        p = r.pose()
        self.assertLess(math.hypot(p[0] - LOUNGE[0], p[1] - LOUNGE[1]), 0.25)
        self.assertTrue(r.passed_near(15.45, 11.0, 0.5), 'did not go round through the corridor (D1-04)')
        self.assertTrue(r.passed_near(19.8, 11.0, 0.8), 'did not enter the lounge through D1-07')
        self.assertFalse(r.visited(16.9, 11.5, 17.1, 12.6), 'drove through the blocked door')

    def test_2_fully_blocked_aborts_with_the_reason(self):
        r = self.robot
        self.clear()
        r.send(*KITCHEN)   # from the lounge: through D1-06, or D1-07 + corridor + D1-04
        rospy.sleep(1.0)
        self.blocker.set([DOOR_06, DOOR_07])
        t0 = rospy.Time.now()
        state, text = r.wait(20.0)
        self.blocker.set([])
        self.assertEqual(GoalStatus.ABORTED, state, text)
        self.assertIn('blocked', text)
        self.assertIn('no path', text)
        self.assertLess((rospy.Time.now() - t0).to_sec(), 10.0)
        self.assertTrue(r.plan_cleared(), 'the plan stays drawn after the blocked timeout')
        rospy.sleep(0.7)
        a = r.pose()
        rospy.sleep(0.5)
        b = r.pose()
        self.assertLess(math.hypot(a[0] - b[0], a[1] - b[1]), 0.02, 'still moving after the abort')
        # the robot is still in the lounge
        self.assertGreater(b[0], 17.0)
        # once the obstacles are cleared, the same goal succeeds
        self.clear()
        r.send(*KITCHEN)
        state, text = r.wait(30.0)
        self.assertEqual(GoalStatus.SUCCEEDED, state, text)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'navigator_blocked_rostest', NavigatorBlockedTest)
