#!/usr/bin/env python3
"""rostest of osmag_navigator (navigator.test): a goal two rooms away is reached through the passages, ~make_plan
and osmag/approach_pose answer, preemption stops the robot, a node moved by the observations file is approached at its
new place once osmag/map_version names the new map."""
import math
import os
import sys
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from nav_msgs.srv import GetPlan, GetPlanRequest
from std_msgs.msg import String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from navigator_common import Robot, demo_map, node_sid  # noqa: E402

from actionlib_msgs.msg import GoalStatusArray  # noqa: E402
from osmag_llm.srv import ApproachPose, ApproachPoseRequest, PathLengths, PathLengthsRequest  # noqa: E402

PKG = 'osmag_llm'
# demo map, level 1 (osmag frame): copy room x 11..14 y 2..9 (door D1-12 at (12.45, 9)), corridor y 9..11,
# kitchen x 11..17 y 11..18 (door D1-04 at (15.45, 11)), lobby x 2..11 y 2..9
KITCHEN_GOAL = (13.0, 13.3, 0.0)


class NavigatorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('navigator_rostest')
        cls.robot = Robot()
        cls.robot.wait_ready()

    def test_1_two_rooms_away_through_the_passages(self):
        r = self.robot
        start = r.pose()
        self.assertIsNotNone(start)
        self.assertAlmostEqual(12.45, start[0], delta=0.05)  # the base started where asked, in osmag
        r.send(*KITCHEN_GOAL)
        state, text = r.wait(40.0)
        self.assertEqual(GoalStatus.SUCCEEDED, state, text)
        p = r.pose()
        self.assertLess(math.hypot(p[0] - KITCHEN_GOAL[0], p[1] - KITCHEN_GOAL[1]), 0.25)
        self.assertLess(abs(math.atan2(math.sin(p[2]), math.cos(p[2]))), 0.25)
        self.assertTrue(r.passed_near(12.45, 9.0, 0.45), 'did not leave the copy room through D1-12')
        self.assertTrue(r.visited(11.0, 9.1, 17.0, 10.9), 'did not drive along the corridor')
        self.assertTrue(r.passed_near(15.45, 11.0, 0.45), 'did not enter the kitchen through D1-04')
        self.assertGreaterEqual(r.plans, 1)
        self.assertTrue(r.plan_cleared(), 'the plan stays drawn after the goal was reached')

    def test_2_make_plan_and_approach_pose(self):
        rospy.wait_for_service('osmag_navigator/make_plan', 10.0)
        make_plan = rospy.ServiceProxy('osmag_navigator/make_plan', GetPlan)
        req = GetPlanRequest()
        req.start = PoseStamped()
        req.start.header.frame_id = 'osmag'
        req.start.pose.position.x, req.start.pose.position.y = 6.5, 5.5      # lobby
        req.start.pose.orientation.w = 1.0
        req.goal = PoseStamped()
        req.goal.header.frame_id = 'osmag'
        req.goal.pose.position.x, req.goal.pose.position.y = 21.0, 14.5     # lounge
        req.goal.pose.orientation.w = 1.0
        plan = make_plan(req).plan
        self.assertGreater(len(plan.poses), 2)
        self.assertEqual('osmag', plan.header.frame_id)
        first, last = plan.poses[0].pose.position, plan.poses[-1].pose.position
        self.assertLess(math.hypot(first.x - 6.5, first.y - 5.5), 0.1)
        self.assertLess(math.hypot(last.x - 21.0, last.y - 14.5), 0.1)
        # an unreachable goal (outside the building) gives an empty plan
        req.goal.pose.position.x, req.goal.pose.position.y = 40.0, 40.0
        self.assertEqual(0, len(make_plan(req).plan.poses))

        rospy.wait_for_service('osmag/approach_pose', 10.0)
        approach = rospy.ServiceProxy('osmag/approach_pose', ApproachPose)
        m = demo_map()
        fridge = node_sid(m, 'kitchen', 'fridge')
        res = approach(ApproachPoseRequest(node_id=fridge.sid, from_robot=True))
        self.assertTrue(res.success, res.message)
        self.assertTrue(res.same_level)
        self.assertEqual('kitchen', res.area_name)
        self.assertEqual('osmag', res.pose.header.frame_id)
        d = math.hypot(res.pose.pose.position.x - fridge.x, res.pose.pose.position.y - fridge.y)
        self.assertAlmostEqual(d, res.distance, delta=1e-6)
        self.assertGreaterEqual(d, 0.6 - 1e-6)
        self.assertLessEqual(d, 1.5 + 1e-6)
        q = res.pose.pose.orientation
        yaw = 2.0 * math.atan2(q.z, q.w)
        want = math.atan2(fridge.y - res.pose.pose.position.y, fridge.x - res.pose.pose.position.x)
        self.assertLess(abs(math.atan2(math.sin(yaw - want), math.cos(yaw - want))), 1e-3)
        # a viewpoint: its own pose
        vp = [s for s in m.semantic_nodes.values() if s.kind == 'viewpoint' and s.level == '1'][0]
        res = approach(ApproachPoseRequest(node_id=vp.sid))
        self.assertTrue(res.success, res.message)
        self.assertTrue(res.from_viewpoint)
        self.assertAlmostEqual(vp.x, res.pose.pose.position.x, delta=0.06)
        # a node on level 2: other level
        lectern = node_sid(m, 'seminar room', 'lectern')
        res = approach(ApproachPoseRequest(node_id=lectern.sid))
        self.assertFalse(res.success)
        self.assertFalse(res.same_level)
        self.assertIn('other level', res.message)
        res = approach(ApproachPoseRequest(node_id='o000000'))
        self.assertFalse(res.success)
        self.assertIn('no semantic node', res.message)

    def test_3_preempt_stops_and_new_goals_replace(self):
        r = self.robot
        r.send(6.5, 5.5)  # the lobby, some 12 m away
        rospy.sleep(1.5)
        moving = r.pose()
        self.assertGreater(abs(r.twist[0]) + abs(r.twist[1]), 0.05, 'not moving before the cancel')
        self.assertGreater(r.last_plan, 0, 'no plan drawn while driving')
        r.client.cancel_goal()
        state, text = r.wait(5.0)
        self.assertEqual(GoalStatus.PREEMPTED, state, text)
        self.assertTrue(r.plan_cleared(), 'the plan stays drawn after the cancel')
        rospy.sleep(0.7)  # the base's cmd_timeout is 0.5 s: a stop command or silence both stop it
        a = r.pose()
        rospy.sleep(1.0)
        b = r.pose()
        self.assertLess(math.hypot(a[0] - b[0], a[1] - b[1]), 0.02, 'still moving after the preemption')
        self.assertLess(abs(r.twist[0]), 1e-6)
        self.assertIsNotNone(moving)
        # a new goal while one is active replaces it
        r.send(6.5, 5.5)
        rospy.sleep(1.0)
        r.send(*KITCHEN_GOAL)
        state, text = r.wait(30.0)
        self.assertEqual(GoalStatus.SUCCEEDED, state, text)
        p = r.pose()
        self.assertLess(math.hypot(p[0] - KITCHEN_GOAL[0], p[1] - KITCHEN_GOAL[1]), 0.25)


    def test_4_path_lengths_one_start_many_goals(self):
        rospy.wait_for_service('osmag/path_lengths', 10.0)
        lengths = rospy.ServiceProxy('osmag/path_lengths', PathLengths)
        make_plan = rospy.ServiceProxy('osmag_navigator/make_plan', GetPlan)

        def pose(x, y, frame='osmag'):
            p = PoseStamped()
            p.header.frame_id = frame
            p.pose.position.x, p.pose.position.y = x, y
            p.pose.orientation.w = 1.0
            return p
        start = pose(6.5, 5.5)                                    # lobby
        goals = [pose(21.0, 14.5), pose(13.0, 13.3), pose(40.0, 40.0), pose(13.0, 13.3)]
        res = lengths(PathLengthsRequest(start=start, goals=goals, goal_levels=['', '1', '', '2']))
        self.assertTrue(res.success, res.message)
        self.assertEqual(4, len(res.lengths))
        for i in (0, 1):  # reachable: at least the straight line, about make_plan's (shortcut) length
            g = goals[i].pose.position
            self.assertGreater(res.lengths[i], math.hypot(g.x - 6.5, g.y - 5.5))
            plan = make_plan(GetPlanRequest(start=start, goal=goals[i])).plan.poses
            plan_len = sum(math.hypot(b.pose.position.x - a.pose.position.x, b.pose.position.y - a.pose.position.y)
                           for a, b in zip(plan, plan[1:]))
            self.assertGreater(res.lengths[i], 0.98 * plan_len)
            self.assertLess(res.lengths[i], 1.15 * plan_len)
        self.assertEqual(-1.0, res.lengths[2])                   # outside the building
        self.assertEqual(-1.0, res.lengths[3])                   # another level
        self.assertIn('goal 3: on level', res.message)
        bad = lengths(PathLengthsRequest(start=start, goals=goals, goal_levels=['1']))
        self.assertFalse(bad.success)
        self.assertIn('goal_levels', bad.message)
        self.assertEqual(0, len(bad.lengths))
        # a goal that is not a number is unreachable and named (it was planned from "(-nan, -nan)")
        inf = lengths(PathLengthsRequest(start=start, goals=[pose(float('inf'), 1.0), goals[0]]))
        self.assertTrue(inf.success, inf.message)
        self.assertEqual(-1.0, inf.lengths[0])
        self.assertGreater(inf.lengths[1], 0.0)
        self.assertIn("goal 0: the pose's position is not finite (inf, 1.0", inf.message)
        self.assertNotIn('nan', inf.message)
        # more goals than ~path_lengths_max_goals (256): refused at once (planning them held the control loop)
        t0 = time.monotonic()
        big = lengths(PathLengthsRequest(start=start, goals=[goals[0]] * 257))
        self.assertFalse(big.success)
        self.assertIn('more than ~path_lengths_max_goals (256)', big.message)
        self.assertLess(time.monotonic() - t0, 2.0)

    def test_5_move_base_simple_goal_is_accepted(self):
        r = self.robot
        statuses = []
        sub = rospy.Subscriber('move_base/status', GoalStatusArray, lambda m: statuses.append(m), queue_size=20)
        pub = rospy.Publisher('move_base_simple/goal', PoseStamped, queue_size=1, latch=True)
        goal = PoseStamped()
        goal.header.frame_id = 'osmag'
        goal.header.stamp = rospy.Time.now()
        goal.pose.position.x, goal.pose.position.y = 13.0, 15.0   # kitchen, 1.7 m from the last goal
        goal.pose.orientation.w = 1.0
        pub.publish(goal)
        deadline = rospy.Time.now() + rospy.Duration(25.0)
        reached = False
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            p = r.pose()
            if p and math.hypot(p[0] - 13.0, p[1] - 15.0) < 0.25 and abs(r.twist[0]) < 1e-3:
                reached = True
                break
            rospy.sleep(0.2)
        sub.unregister()
        self.assertTrue(reached, 'the goal from move_base_simple/goal was not driven to')
        self.assertTrue(any(s.status == GoalStatus.SUCCEEDED for m in statuses for s in m.status_list))

    def test_6_a_moved_node_is_followed(self):
        from osmag_llm.map.observations import Observations, map_version, resolve_path
        path = resolve_path(rospy.get_param('~observations_file'))
        map_file = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'maps', 'demo_building.osm')
        self.addCleanup(lambda: os.path.exists(path) and os.remove(path))
        fridge = node_sid(demo_map(), 'kitchen', 'fridge')
        rospy.wait_for_service('osmag/approach_pose', 10.0)
        approach = rospy.ServiceProxy('osmag/approach_pose', ApproachPose)
        res = approach(ApproachPoseRequest(node_id=fridge.sid))
        self.assertTrue(res.success and res.area_name == 'kitchen', res)
        # the fridge is seen in the lounge (x 19..23, y 11..18): the observations file moves its node (same id)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        obs = Observations(map_file, path)
        obs.seen('fridge', 21.0, 14.5, '1', 0.9, 'navigator_rostest', move_sid=fridge.sid, z=0.9)
        self.assertEqual('', obs.write())
        pub = rospy.Publisher('osmag/map_version', String, queue_size=1, latch=True)
        pub.publish(String(data=map_version(map_file, path)))
        end = time.monotonic() + 10.0
        while time.monotonic() < end:
            res = approach(ApproachPoseRequest(node_id=fridge.sid))
            if res.success and res.area_name == 'lounge':
                break
            time.sleep(0.2)
        self.assertTrue(res.success, res.message)
        self.assertEqual('lounge', res.area_name, 'the navigator still approaches the fridge in the kitchen')
        p = res.pose.pose.position
        self.assertLessEqual(math.hypot(p.x - 21.0, p.y - 14.5), 1.5 + 1e-6)
        # a broken observations file: the navigator keeps the last good map and says so
        with open(path, 'w') as f:
            f.write('<osm><way id="1"/></osm>')
        pub.publish(String(data='broken'))
        time.sleep(1.0)
        res = approach(ApproachPoseRequest(node_id=fridge.sid))
        self.assertTrue(res.success and res.area_name == 'lounge', res)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'navigator_rostest', NavigatorTest)
