#!/usr/bin/env python3
"""rostest of the whole search in simulation (sim_search.test, sim_search_waypoints.test): osmag_sim on
maps/demo_building.osm with config/sim/worlds/demo_building.yaml, retrieval_server (offline), detection_server
(ground-truth detector + verifier), search_executive, and move_base from osmag_navigator (sim_search.test) or the
waypoint stand-in (sim_search_waypoints.test).

Cases: the simulator's topics, tf and visible_objects; "find the measuring cup" (never mapped; on the kitchen
counter) is found in the kitchen or the pantry within 0.3 m of the truth and within ~time_limit_s; a cancelled
search ends PREEMPTED quickly and the robot stops; an empty query is BAD_QUERY.

~navigator: 'osmag' needs the osmag_navigator binary; when it is not built (issue 7) the test writes a skipped
result (with the reason) instead of failing.
"""
import math
import os
import sys
import time
import unittest

import actionlib
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from sensor_msgs.msg import CameraInfo, Image, JointState

PKG = 'osmag_llm'
NAME = 'sim_search_rostest'


def _result_file():
    for a in sys.argv:
        if a.startswith('--gtest_output=xml:'):
            return a[len('--gtest_output=xml:'):]
    return ''


def write_skip(reason, cases):
    """A JUnit file with skipped test cases where rostest expects the node's results."""
    from xml.sax.saxutils import quoteattr
    path = _result_file()
    print('[%s] SKIPPED: %s' % (NAME, reason))
    if not path:
        return
    d = os.path.dirname(path)
    if d and not os.path.isdir(d):
        os.makedirs(d)
    with open(path, 'w') as f:
        f.write('<?xml version="1.0" encoding="utf-8"?>\n<testsuite name="%s" tests="%d" errors="0" failures="0" '
                'skipped="%d" time="0.0">\n' % (NAME, len(cases), len(cases)))
        for c in cases:
            f.write('  <testcase classname="%s.SimSearch" name="%s" time="0.0"><skipped message=%s/></testcase>\n'
                    % (NAME, c, quoteattr(reason)))
        f.write('</testsuite>\n')


class SimSearch(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node(NAME)
        from osmag_llm.msg import FindObjectAction
        from osmag_llm.sim import load_world
        cls.world = load_world(rospy.get_param('~world_file'))
        cls.time_limit = float(rospy.get_param('~time_limit_s', 80.0))
        cls.tf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.tf)
        cls.client = actionlib.SimpleActionClient('find_object', FindObjectAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), 'find_object did not come up'

    def robot_xy(self):
        t = self.tf.lookup_transform('osmag', 'base_link', rospy.Time(0), rospy.Duration(2.0))
        return t.transform.translation.x, t.transform.translation.y

    def find(self, query, timeout_s=0.0, feedback_cb=None):
        from osmag_llm.msg import FindObjectGoal
        self.client.send_goal(FindObjectGoal(query=query, timeout_s=timeout_s), feedback_cb=feedback_cb)

    # ------------------------------------------------------------------------------------------------
    def test_a_simulator_topics_tf_and_visible_objects(self):
        from osmag_llm.srv import VisibleObjects
        info = rospy.wait_for_message('/head_camera/rgb/camera_info', CameraInfo, timeout=10.0)
        self.assertEqual((info.width, info.height), (320, 240))
        rgb = rospy.wait_for_message('/head_camera/rgb/image_raw', Image, timeout=10.0)
        depth = rospy.wait_for_message('/head_camera/depth_registered/image_raw', Image, timeout=10.0)
        self.assertEqual((rgb.encoding, depth.encoding), ('rgb8', '32FC1'))
        js = rospy.wait_for_message('/joint_states', JointState, timeout=5.0)
        self.assertIn('head_pan_joint', js.name)
        self.assertIn('head_tilt_joint', js.name)
        t = self.tf.lookup_transform('map', 'head_camera_rgb_optical_frame', rospy.Time(0), rospy.Duration(5.0))
        self.assertAlmostEqual(t.transform.translation.z, 1.1, delta=0.05)
        # a camera at the kitchen's first viewpoint (14.8, 12.5, yaw 0.70) sees the cup that was never mapped
        from geometry_msgs.msg import PoseStamped
        from osmag_llm.sim.camera import camera_pose, matrix_to_quat
        pos, R = camera_pose(14.8, 12.5, 0.70, 0.0, 0.0)
        ps = PoseStamped()
        ps.header.frame_id = 'map'
        ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = pos
        (ps.pose.orientation.x, ps.pose.orientation.y, ps.pose.orientation.z,
         ps.pose.orientation.w) = matrix_to_quat(R)
        rospy.wait_for_service('visible_objects', 5.0)
        resp = rospy.ServiceProxy('visible_objects', VisibleObjects)(camera_pose=ps, camera_info=info)
        labels = [o.label for o in resp.objects]
        self.assertIn('measuring cup', labels)
        cup = resp.objects[labels.index('measuring cup')]
        self.assertAlmostEqual(cup.position.x, 16.75, delta=1e-3)
        self.assertNotIn('kettle', labels)                     # it moved to the pantry

    def test_b_find_the_measuring_cup(self):
        truth = self.world.find('measuring_cup')
        self.assertIsNotNone(truth)
        states = []
        t0 = time.monotonic()
        self.find('find the measuring cup', self.time_limit, lambda fb: states.append(fb.state))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(self.time_limit + 15.0)), 'no result in time')
        took = time.monotonic() - t0
        r = self.client.get_result()
        rospy.loginfo('%s: %s (%.1f s, %.1f m): %s\n  %s', NAME, r.outcome, took, r.path_length_m, r.message,
                      '\n  '.join(r.visits))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, r.message)
        self.assertTrue(r.found, r.message)
        self.assertEqual(r.outcome, 0)
        self.assertEqual(r.object, 'measuring cup')
        self.assertIn(r.node.room_name, ('kitchen', 'pantry'))
        p = r.position.point
        err = math.sqrt((p.x - truth.x) ** 2 + (p.y - truth.y) ** 2 + (p.z - truth.z) ** 2)
        # seen on the way (WATCH) and confirmed where the robot stopped: from farther away (up to ~6 m) than a
        # response node's approach pose, so the 10 cm cup's depth-based position is coarser
        tol = 0.45 if r.found_on_the_way else 0.3
        self.assertLessEqual(err, tol, 'found at (%.2f, %.2f, %.2f), truth (%.2f, %.2f, %.2f)'
                             % (p.x, p.y, p.z, truth.x, truth.y, truth.z))
        self.assertEqual(r.position.header.frame_id, 'map')
        self.assertLessEqual(took, self.time_limit)
        self.assertGreaterEqual(r.nodes_visited, 1)
        self.assertGreater(r.path_length_m, 1.0)                 # it drove from the corridor into the kitchen
        for s in ('RETRIEVING', 'NAVIGATING', 'DETECTING', 'DONE'):
            self.assertIn(s, states)
        x, y = self.robot_xy()
        if r.found_on_the_way:
            # stopped on the way: the robot stands within sight of the cup, short of the response node
            self.assertLess(math.hypot(x - truth.x, y - truth.y), 7.0)
            self.assertIn('on the way to', r.message)
        else:
            # the robot stands in the room of the response node it found the cup from
            room = self.world.osm_map.area_at((x, y), '1')
            self.assertEqual(room.name if room else None, r.node.room_name)

    def test_c_cancel_stops_the_search(self):
        seen = []
        self.find('kettle', 0.0, lambda fb: seen.append(fb.state))
        end = time.monotonic() + 30.0
        while 'NAVIGATING' not in seen and time.monotonic() < end:
            time.sleep(0.05)
        self.assertIn('NAVIGATING', seen)
        time.sleep(1.5)
        t0 = time.monotonic()
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10.0)))
        self.assertLess(time.monotonic() - t0, 3.0)
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        r = self.client.get_result()
        self.assertEqual(r.outcome, 5)                           # PREEMPTED
        self.assertFalse(r.found)
        # move_base was cancelled too: the robot comes to a stop
        time.sleep(1.0)
        a = self.robot_xy()
        time.sleep(1.0)
        b = self.robot_xy()
        self.assertLess(math.hypot(a[0] - b[0], a[1] - b[1]), 0.05)

    def test_d_empty_query(self):
        self.find('   ')
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertEqual(self.client.get_result().outcome, 7)    # BAD_QUERY


CASES = ['test_a_simulator_topics_tf_and_visible_objects', 'test_b_find_the_measuring_cup',
         'test_c_cancel_stops_the_search', 'test_d_empty_query']

if __name__ == '__main__':
    import rostest
    opts = dict(a[1:].split(':=', 1) for a in sys.argv[1:] if a.startswith('_') and ':=' in a)
    navigator = opts.get('navigator', 'waypoints')
    if navigator == 'osmag' and opts.get('navigator_launched', 'true').lower() != 'true':
        write_skip('osmag_navigator was not built when CMake ran (issue 7): the full-stack simulation test needs '
                   'it (sim_search_waypoints.test runs the same cases with a stand-in move_base)', CASES)
        sys.exit(0)
    if navigator == 'osmag':
        # after the devel space (its osmag_llm holds the generated messages)
        sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'src'))
        from osmag_llm.cli.native import find_binary
        if not find_binary('osmag_navigator'):
            write_skip('osmag_navigator is not built (issue 7): the full-stack simulation test needs it '
                       '(sim_search_waypoints.test runs the same cases with a stand-in move_base)', CASES)
            sys.exit(0)
    rostest.rosrun(PKG, NAME, SimSearch)
