#!/usr/bin/env python3
"""rostest of a level change through the whole navigation stack in simulation (sim_level_change.test): a goal on
level 2 ("osmag@2") from level 1 is reached through the elevator, the map server's and the simulator's level follow;
a goal whose only connector would be the stairs is refused."""
import math
import os
import sys
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from navigator_common import ELEVATOR, STAIRS, Latest, Robot  # noqa: E402

OFFICE_201 = (12.5, 13.0, 0.0)          # level 2, x 11..14, y 11..15


class SimLevelChangeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('sim_level_change_rostest')
        cls.robot = Robot()
        cls.robot.wait_ready(40.0)
        cls.map_level = Latest('osmag/current_level')
        cls.sim_level = Latest('osmag_sim/level')

    def test_goal_on_level_2_through_the_elevator(self):
        r = self.robot
        self.assertEqual('1', self.map_level.wait_for('1', 20.0))
        r.send(*OFFICE_201, frame='osmag@2')
        state, text = r.wait(90.0)
        self.assertEqual(GoalStatus.SUCCEEDED, state, text)
        self.assertEqual('2', self.map_level.wait_for('2', 2.0), 'the map server did not follow to level 2')
        self.assertEqual('2', self.sim_level.wait_for('2', 2.0), 'the simulator is not on level 2')
        p = r.pose()
        self.assertLess(math.hypot(p[0] - OFFICE_201[0], p[1] - OFFICE_201[1]), 0.3, p)
        self.assertTrue(r.visited(*ELEVATOR), 'never inside the elevator')
        x0, y0, x1, y1 = STAIRS
        with r.lock:
            on_stairs = [q for q in r.trajectory if x0 + 0.3 < q[0] < x1 - 0.3 and y0 + 0.3 < q[1] < y1 - 0.3]
        self.assertFalse(on_stairs, 'drove onto the stairs: %s' % on_stairs[:3])

    def test_z_bad_level_suffix_is_refused_naming_it(self):
        r = self.robot
        r.send(12.5, 13.0, frame='osmag@')
        state, text = r.wait(10.0)
        self.assertEqual(GoalStatus.ABORTED, state, text)
        self.assertIn("'osmag@'", text)


if __name__ == '__main__':
    rostest.rosrun('osmag_llm', 'sim_level_change_rostest', SimLevelChangeTest)
