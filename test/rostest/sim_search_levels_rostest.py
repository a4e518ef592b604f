#!/usr/bin/env python3
"""rostest of a search that changes level in simulation (sim_search_levels.test): the whole stack on the demo
building, the robot on level 1, the lectern only on level 2 (seminar room).

a. "find the lectern on the second floor" (every response node on level 2), cancelled as soon as the executive reports
   CHANGING_LEVEL: PREEMPTED at once, the robot still on level 1 and the map server agreeing.
b. "find the lectern": this level's response nodes first, then CHANGING_LEVEL: the robot drives into the elevator
   (never onto the stairs), rides it (the simulator's change_level), the map server's level follows, and the lectern
   is found in the seminar room on level 2.
"""
import math
import os
import sys
import threading
import time
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from navigator_common import ELEVATOR, STAIRS, Latest  # noqa: E402

NAME = 'sim_search_levels_rostest'
SUCCESS, PREEMPTED = 0, 5          # FindObject.action


class SimSearchLevels(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node(NAME)
        from osmag_llm.msg import FindObjectAction
        from osmag_llm.map import load_map
        from osmag_llm.map.observations import resolve_path
        cls.map = load_map(rospy.get_param('~map_file'))
        cls.obs_file = resolve_path(rospy.get_param('~observations_file'))
        cls.limit = float(rospy.get_param('~case_limit_s', 200.0))
        cls.tf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.tf)
        cls.map_level = Latest('osmag/current_level')
        cls.sim_level = Latest('osmag_sim/level')
        cls.lock, cls.trajectory = threading.Lock(), []
        cls.client = actionlib.SimpleActionClient('find_object', FindObjectAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), 'find_object did not come up'
        threading.Thread(target=cls._record, daemon=True).start()

    @classmethod
    def tearDownClass(cls):
        for p in (cls.obs_file, cls.obs_file + '.history'):
            if os.path.exists(p) and not os.path.isdir(p):
                os.remove(p)

    @classmethod
    def _record(cls):
        """The robot's (x, y, sim level) at 5 Hz."""
        while not rospy.is_shutdown():
            try:
                t = cls.tf.lookup_transform('osmag', 'base_link', rospy.Time(0), rospy.Duration(0.5))
                with cls.lock:
                    cls.trajectory.append((t.transform.translation.x, t.transform.translation.y, cls.sim_level.value))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
                pass
            time.sleep(0.2)

    def lectern(self):
        found = [n for n in self.map.semantic_nodes.values() if n.kind == 'object' and n.label == 'lectern']
        self.assertEqual(1, len(found), 'the demo map should hold one lectern')
        return found[0]

    def send(self, query, states):
        from osmag_llm.msg import FindObjectGoal
        self.client.send_goal(FindObjectGoal(query=query, timeout_s=self.limit),
                              feedback_cb=lambda fb: states.append((fb.state, fb.level, fb.room_name)))

    def result(self, query, t0):
        self.assertTrue(self.client.wait_for_result(rospy.Duration(self.limit + 20.0)), 'no result for %r' % query)
        r = self.client.get_result()
        rospy.loginfo('%s: %r -> %d in %.1f s, %.1f m: %s\n  %s', NAME, query, r.outcome, time.monotonic() - t0,
                      r.path_length_m, r.message, '\n  '.join(r.visits))
        return r

    def test_a_cancel_while_changing_level(self):
        self.assertEqual('1', self.map_level.wait_for('1', 30.0))
        states, t0 = [], time.monotonic()
        self.send('find the lectern on the second floor', states)
        end = time.monotonic() + self.limit
        while time.monotonic() < end and not any(s[0] == 'CHANGING_LEVEL' for s in states):
            time.sleep(0.05)
        self.assertTrue(any(s[0] == 'CHANGING_LEVEL' for s in states), 'no CHANGING_LEVEL: %s' % states)
        tc = time.monotonic()
        self.client.cancel_goal()
        r = self.result('find the lectern (cancelled)', t0)
        self.assertEqual(GoalStatus.PREEMPTED, self.client.get_state(), r.message)
        self.assertEqual(PREEMPTED, r.outcome, r.message)
        self.assertEqual('CHANGING_LEVEL', [x[0] for x in states if x[0] != 'DONE'][-1], states)
        self.assertFalse([x for x in states if x[0] in ('NAVIGATING', 'DETECTING')], 'searched before the change')
        self.assertLess(time.monotonic() - tc, 10.0, 'the cancel took too long')
        self.assertEqual('1', self.sim_level.wait_for('1', 2.0))
        self.assertEqual('1', self.map_level.value, 'the map server does not agree with the simulator')

    def test_b_found_on_level_2_through_the_elevator(self):
        with self.lock:
            del self.trajectory[:]
        self.assertEqual('1', self.sim_level.wait_for('1', 5.0))
        states, t0 = [], time.monotonic()
        self.send('find the lectern', states)
        r = self.result('find the lectern', t0)
        self.assertEqual(GoalStatus.SUCCEEDED, self.client.get_state(), r.message)
        self.assertTrue(r.found and r.outcome == SUCCESS, r.message)
        self.assertEqual(r.node.room_name, 'seminar room', r.message)
        names = [s[0] for s in states]
        self.assertIn('CHANGING_LEVEL', names, names)
        # the level change comes after this level's nodes: nothing was searched on level 2 before it
        first = names.index('CHANGING_LEVEL')
        self.assertTrue(all(s[1] != '2' for s in states[:first] if s[0] == 'DETECTING'), states[:first])
        self.assertEqual('2', self.map_level.wait_for('2', 5.0), 'the map server did not follow to level 2')
        self.assertEqual('2', self.sim_level.value)
        lec, p = self.lectern(), r.position.point
        self.assertEqual('2', lec.level)
        self.assertLess(math.hypot(p.x - lec.x, p.y - lec.y), 1.0, 'found at (%.2f, %.2f), lectern (%.2f, %.2f)'
                        % (p.x, p.y, lec.x, lec.y))
        with self.lock:
            traj = list(self.trajectory)
        x0, y0, x1, y1 = ELEVATOR
        self.assertTrue(any(x0 < q[0] < x1 and y0 < q[1] < y1 and q[2] == '1' for q in traj), 'never in the elevator')
        x0, y0, x1, y1 = STAIRS
        on_stairs = [q for q in traj if x0 + 0.3 < q[0] < x1 - 0.3 and y0 + 0.3 < q[1] < y1 - 0.3]
        self.assertFalse(on_stairs, 'drove onto the stairs: %s' % on_stairs[:3])


if __name__ == '__main__':
    rostest.rosrun('osmag_llm', NAME, SimSearchLevels)
