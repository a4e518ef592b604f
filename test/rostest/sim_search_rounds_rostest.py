#!/usr/bin/env python3
"""rostest of the search past the first answer in simulation (sim_search_rounds.test): the whole stack on
config/sim/worlds/search_rounds.yaml, each case bounded by ~case_limit_s.

a. "find the backpack" (never mapped, in the corridor ahead of the start): seen on the way (WATCH), the robot stops
   short of the response node, a detection there confirms it (found_on_the_way).
b. "find the vacuum cleaner" (mapped, gone) with budget_rooms 2: BUDGET_EXHAUSTED after 2 rooms; budgets out of
   range (-1 rooms, NaN / inf metres) are BAD_GOAL at once, nothing moved.
c. "find the kettle" (moved from the kitchen to the lounge): the first answer's nodes are searched, a later
   retrieval round finds it; the observations file records the miss and the sighting (the stale kettle node moved,
   same stable id), and the retrieval server follows the new map version.
d. "find the kettle" again: found at the first response node (the moved node).
e. "find the umbrella" (never mapped, in the far corner of the robotics lab, which no retrieval round of the test
   names): found by the sweep round, from a view of the lab other than its centre.
"""
import math
import os
import shutil
import time
import unittest

import actionlib
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from std_msgs.msg import String

PKG = 'osmag_llm'
NAME = 'sim_search_rounds_rostest'
BUDGET_EXHAUSTED, BAD_GOAL, SUCCESS = 11, 10, 0


class SimSearchRounds(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node(NAME)
        from osmag_llm.msg import FindObjectAction
        from osmag_llm.map.observations import resolve_path
        from osmag_llm.sim import load_world
        cls.world = load_world(rospy.get_param('~world_file'))
        cls.map_file = rospy.get_param('~map_file')
        cls.obs_file = resolve_path(rospy.get_param('~observations_file'))
        cls.limit = float(rospy.get_param('~case_limit_s', 200.0))
        cls.tf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.tf)
        cls.versions = {}
        rospy.Subscriber('osmag/map_version', String, lambda m: cls.versions.__setitem__('written', m.data))
        rospy.Subscriber('retrieval_server/map_version', String,
                         lambda m: cls.versions.__setitem__('retrieval', m.data))
        cls.client = actionlib.SimpleActionClient('find_object', FindObjectAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), 'find_object did not come up'
        cls.kettle_stale = None

    @classmethod
    def tearDownClass(cls):
        for p in (cls.obs_file, cls.obs_file + '.history'):
            if os.path.isdir(p):
                shutil.rmtree(p, ignore_errors=True)
            elif os.path.exists(p):
                os.remove(p)

    def robot_xy(self):
        t = self.tf.lookup_transform('osmag', 'base_link', rospy.Time(0), rospy.Duration(2.0))
        return t.transform.translation.x, t.transform.translation.y

    def search(self, query, limit=None, **goal):
        from osmag_llm.msg import FindObjectGoal
        limit = limit or self.limit
        t0 = time.monotonic()
        self.client.send_goal(FindObjectGoal(query=query, timeout_s=limit, **goal))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(limit + 20.0)), 'no result for %r in time' % query)
        r = self.client.get_result()
        rospy.loginfo('%s: %r -> %d in %.1f s, %.1f m, rooms %d, rounds %d: %s\n  %s\n  %s', NAME, query, r.outcome,
                      time.monotonic() - t0, r.path_length_m, r.rooms_visited, r.rounds_total, r.message,
                      '\n  '.join(r.rounds), '\n  '.join(r.visits))
        return r, time.monotonic() - t0

    def near(self, r, truth, tol):
        p = r.position.point
        err = math.hypot(p.x - truth.x, p.y - truth.y)
        self.assertLessEqual(err, tol, 'found at (%.2f, %.2f), truth (%.2f, %.2f)' % (p.x, p.y, truth.x, truth.y))

    def back_to_start(self):
        """Drive the robot to the world's start pose (move_base), so a case does not depend on where the case
        before it ended (the budget case ends in whichever rooms its search chose)."""
        from geometry_msgs.msg import PoseStamped
        from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
        mb = actionlib.SimpleActionClient('move_base', MoveBaseAction)
        self.assertTrue(mb.wait_for_server(rospy.Duration(10.0)), 'no move_base')
        goal = MoveBaseGoal(target_pose=PoseStamped())
        goal.target_pose.header.frame_id = 'osmag'
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = self.world.start.x, self.world.start.y
        goal.target_pose.pose.orientation.z = math.sin(0.5 * self.world.start.yaw)
        goal.target_pose.pose.orientation.w = math.cos(0.5 * self.world.start.yaw)
        mb.send_goal(goal)
        self.assertTrue(mb.wait_for_result(rospy.Duration(120.0)), 'not back at the start')
        x, y = self.robot_xy()
        self.assertLess(math.hypot(x - self.world.start.x, y - self.world.start.y), 0.5)

    def found_visit(self, r):
        lines = [v for v in r.visits if ': found' in v]
        self.assertEqual(len(lines), 1, r.visits)
        return lines[0]

    # ------------------------------------------------------------------------------------------------
    def test_a_hit_on_the_way(self):
        r, took = self.search('find the backpack')
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, r.message)
        self.assertTrue(r.found and r.found_on_the_way, r.message)
        self.assertIn('on the way to', r.message)
        self.near(r, self.world.find('backpack'), 0.5)
        self.assertEqual(r.nodes_visited, 1)
        # stopped in the corridor, short of the first response node (in a room)
        x, y = self.robot_xy()
        room = self.world.osm_map.area_at((x, y), '1')
        self.assertEqual(room.name if room else None, '1F corridor')
        self.assertLess(r.path_length_m, 4.0)
        self.assertLessEqual(took, self.limit)

    def test_b_budget_ends_the_search(self):
        for goal in ({'budget_rooms': -1}, {'budget_distance_m': float('nan')}, {'budget_distance_m': float('inf')}):
            x0 = self.robot_xy()
            r, took = self.search('find the vacuum cleaner', 20.0, **goal)
            self.assertEqual(r.outcome, BAD_GOAL, r.message)
            self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
            self.assertLess(took, 5.0)
            x1 = self.robot_xy()
            self.assertLess(math.hypot(x1[0] - x0[0], x1[1] - x0[1]), 0.05)
        r, took = self.search('find the vacuum cleaner', budget_rooms=2)
        self.assertEqual(r.outcome, BUDGET_EXHAUSTED, r.message)
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertFalse(r.found)
        self.assertEqual(r.rooms_visited, 2)
        self.assertIn('budget_rooms 2 spent', r.message)
        self.assertIn('budget spent', r.rounds[-1])
        self.assertLessEqual(took, self.limit)

    def test_c_moved_object_found_in_a_later_round(self):
        from osmag_llm.map.observations import MISSED_COUNT, SEEN_BY, load_map_with_observations
        self.back_to_start()
        r, took = self.search('find the kettle')
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, r.message)
        self.assertEqual(r.node.room_name, 'lounge')
        self.near(r, [o for o in self.world.objects_on('1') if o.label == 'kettle' and o.source == 'moved'][0], 0.5)
        self.assertGreaterEqual(r.rounds_total, 2)
        self.assertIn('nodes exhausted', r.rounds[0])
        found = self.found_visit(r)
        self.assertFalse(found.startswith('r1 '), found)             # not in the first answer
        self.assertTrue(any(v.startswith('r1 ') and ': not_found' in v and '(kitchen)' in v for v in r.visits))
        # the observations: the stale kettle node of the kitchen moved to where the kettle was seen, same id
        stale = [v.split()[2] for v in r.visits if v.startswith('r1 ') and ' object (kitchen) kettle' in v]
        self.assertEqual(len(stale), 1, r.visits)
        SimSearchRounds.kettle_stale = stale[0]
        self.assertTrue(os.path.isfile(self.obs_file), self.obs_file)
        m = load_map_with_observations(self.map_file, self.obs_file)
        n = m.semantic_nodes[stale[0]]
        self.assertEqual(m.areas[n.room].name, 'lounge')
        self.assertEqual((n.tags[MISSED_COUNT], n.tags[SEEN_BY]), ('0', 'search_executive'))
        # the retrieval server follows the new version
        end = time.monotonic() + 30.0
        while time.monotonic() < end and (self.versions.get('retrieval') != m.content_hash or
                                          self.versions.get('written') != m.content_hash):
            time.sleep(0.2)
        self.assertEqual(self.versions.get('written'), m.content_hash)
        self.assertEqual(self.versions.get('retrieval'), m.content_hash)

    def test_d_second_search_succeeds_at_the_first_node(self):
        self.assertIsNotNone(self.kettle_stale, 'test c did not run')
        r, took = self.search('find the kettle')
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, r.message)
        self.assertEqual(r.nodes_visited, 1, r.visits)
        self.assertEqual(r.node.node_id, self.kettle_stale)
        self.assertTrue(r.visits[0].startswith('r1 ') and ': found' in r.visits[0], r.visits)
        self.assertEqual(r.rounds_total, 1)

    def test_e_never_mapped_found_by_the_sweep(self):
        r, took = self.search('find the umbrella', limit=1.5 * self.limit)   # two rounds, then a covered sweep
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, r.message)
        self.assertEqual(r.node.room_name, 'robotics lab')
        self.assertEqual(r.node.kind, 'room')
        self.assertIn('/', r.node.node_id)                          # a covering view, not the room's one node
        self.near(r, self.world.find('umbrella'), 0.6)
        self.assertIn('(sweep)', r.rounds[-1])
        self.assertIn('found', r.rounds[-1])
        self.assertTrue(all('(retrieval)' in line for line in r.rounds[:-1]))
        self.assertLessEqual(r.rooms_visited, 15)
        self.assertLessEqual(took, 1.5 * self.limit)


if __name__ == '__main__':
    import rostest
    rostest.rosrun(PKG, NAME, SimSearchRounds)
