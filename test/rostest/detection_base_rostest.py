#!/usr/bin/env python3
"""Detection rostest with ``head/interface: base`` (detection_base.test): the robot turns in place
through cmd_vel (the fake head node integrates it) instead of panning its head."""
import math
import os
import sys
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from osmag_llm.msg import DetectObjectResult

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import detection_fake_world as world  # noqa: E402
from detection_rostest import Client  # noqa: E402

PKG = 'osmag_llm'


class BaseRotationTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.main = Client('detect_object')
        cls.cup = [o for o in world.objects_in_map(rospy.get_param('/fake_world')) if o['label'] == 'cup'][0]
        cls.twists = []
        cls._sub = rospy.Subscriber('/cmd_vel', Twist, cls.twists.append)

    def test_1_found_after_turning_to_the_third_view(self):
        state, res = self.main.run('cup', [0.0, 0.7, 1.4])
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message)
        self.assertTrue(res.found, res.message)
        self.assertEqual(res.views_checked, 3)
        p = res.position.point
        err = math.sqrt(sum((a - b) ** 2 for a, b in zip((p.x, p.y, p.z), self.cup['position'])))
        self.assertLess(err, 0.1, res.message)
        self.assertTrue(any(abs(t.angular.z) > 0.1 for t in self.twists))
        self.assertEqual(self.twists[-1].angular.z, 0.0)      # stopped after turning

    def test_2_preempt_mid_turn(self):
        self.main.send('teapot', [-1.5, 1.5], timeout_s=30.0)
        deadline = time.time() + 10.0
        while time.time() < deadline and not any(fb.view == 2 and fb.state == 'moving' for fb in self.main.feedback):
            time.sleep(0.02)
        time.sleep(0.3)
        t0 = time.time()
        self.main.client.cancel_goal()
        state, res = self.main.wait(10.0)
        self.assertEqual(state, GoalStatus.PREEMPTED, res.message)
        self.assertEqual(res.outcome, DetectObjectResult.PREEMPTED)
        self.assertLess(time.time() - t0, 1.0)
        time.sleep(0.2)
        self.assertEqual(self.twists[-1].angular.z, 0.0)


if __name__ == '__main__':
    rospy.init_node('detection_base_rostest')
    rostest.rosrun(PKG, 'detection_base_rostest', BaseRotationTest)
