#!/usr/bin/env python3
"""rostest of the executive's cold start (sim_cold_start.test, docs/executive.md "Cold start"): search_executive
alone, with ~system_wait_s 4; this node plays the rest of the system and starts it late.

a. Nothing runs (no tf osmag -> base_link, no map server level, no retrieve_nodes, move_base, detect_object): one
   SYSTEM_UNAVAILABLE after the bounded wait, naming what was missing; no response node charged (no visit).
b. The goal is sent first; tf and the map server's latched osmag/current_level, then the retrieval service and the
   move_base / detect_object servers come up 1.5 s and 2.5 s later: the executive waits and the search succeeds.
c. A goal clicked on /move_base_simple/goal during a search ends it PREEMPTED with the message "operator goal".
"""
import threading
import time
import unittest

import actionlib
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped, TransformStamped

PKG = 'osmag_llm'
NAME = 'sim_cold_start_rostest'
SYSTEM_UNAVAILABLE, PREEMPTED = 12, 5


class System(object):
    """The fake rest of the system: tf, retrieve_nodes, move_base (drives for ~drive_s), detect_object."""

    def __init__(self):
        self.started = False
        self.drive_s = 0.5
        self.retrievals = 0

    def start_tf(self):
        from std_msgs.msg import String
        self.level = rospy.Publisher('osmag/current_level', String, queue_size=1, latch=True)  # the map server
        self.level.publish(String(data='1'))
        self.tf = tf2_ros.StaticTransformBroadcaster()
        ts = []
        for parent, child in (('osmag', 'base_link'), ('map', 'osmag')):
            t = TransformStamped()
            t.header.stamp = rospy.Time.now()
            t.header.frame_id, t.child_frame_id = parent, child
            t.transform.translation.x = 8.0 if child == 'base_link' else 0.0
            t.transform.translation.y = 10.0 if child == 'base_link' else 0.0
            t.transform.rotation.w = 1.0
            ts.append(t)
        self.tf.sendTransform(ts)

    def start_servers(self):
        from move_base_msgs.msg import MoveBaseAction
        from osmag_llm.msg import DetectObjectAction
        from osmag_llm.srv import RetrieveNodes
        self.srv = rospy.Service('retrieve_nodes', RetrieveNodes, self.retrieve)
        self.nav = actionlib.SimpleActionServer('move_base', MoveBaseAction, self.drive, auto_start=False)
        self.nav.start()
        self.det = actionlib.SimpleActionServer('detect_object', DetectObjectAction, self.detect, auto_start=False)
        self.det.start()
        self.started = True

    def retrieve(self, req):
        from osmag_llm.msg import ResponseNode
        from osmag_llm.srv import RetrieveNodesResponse
        self.retrievals += 1
        n = ResponseNode(room_id='r62b314', room_name='kitchen', level='1', node_id='ocf410c', kind='object',
                         label='kettle', rank=1)
        n.position.header.frame_id = 'osmag'
        n.position.point.x, n.position.point.y, n.position.point.z = 16.7, 14.4, 0.9
        nodes = [] if 'ocf410c' in req.exclude_node_ids else [n]
        return RetrieveNodesResponse(nodes=nodes, backend='fake', outcome=0)

    def drive(self, goal):
        end = time.monotonic() + self.drive_s
        while time.monotonic() < end:
            if self.nav.is_preempt_requested():
                self.nav.set_preempted()
                return
            time.sleep(0.02)
        self.nav.set_succeeded()

    def detect(self, goal):
        from osmag_llm.msg import DetectObjectResult
        if goal.mode == 'watch':            # never sees anything on the way
            while not self.det.is_preempt_requested() and not rospy.is_shutdown():
                time.sleep(0.02)
            self.det.set_preempted(DetectObjectResult(outcome=6))
            return
        r = DetectObjectResult(found=True, confidence=0.9, outcome=0, message='fake: seen')
        r.position.header.frame_id = 'map'
        r.position.point.x, r.position.point.y, r.position.point.z = 16.7, 14.4, 0.9
        self.det.set_succeeded(r, r.message)


class ColdStart(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node(NAME)
        from osmag_llm.msg import FindObjectAction
        cls.sys = System()
        cls.client = actionlib.SimpleActionClient('find_object', FindObjectAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), 'find_object did not come up'
        cls.click = rospy.Publisher('/move_base_simple/goal', PoseStamped, queue_size=1)

    def search(self, query, wait_s=30.0):
        from osmag_llm.msg import FindObjectGoal
        self.client.send_goal(FindObjectGoal(query=query))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(wait_s)), 'no result in time')
        return self.client.get_result()

    def test_a_nothing_runs_one_systemic_outcome(self):
        t0 = time.monotonic()
        r = self.search('find the kettle')
        took = time.monotonic() - t0
        self.assertEqual(r.outcome, SYSTEM_UNAVAILABLE, r.message)
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        for what in ('tf osmag -> base_link', 'the map', 'retrieve_nodes', 'move_base', 'detect_object'):
            self.assertIn(what, r.message)
        self.assertGreaterEqual(took, 3.5)            # the bounded wait (~system_wait_s 4) ...
        self.assertLess(took, 10.0)                   # ... and no longer
        self.assertEqual((len(r.visits), r.nodes_visited, r.nodes_total), (0, 0, 0))

    def test_b_late_tf_and_servers_are_waited_for(self):
        threading.Timer(1.5, self.sys.start_tf).start()
        threading.Timer(2.5, self.sys.start_servers).start()
        t0 = time.monotonic()
        r = self.search('find the kettle', 40.0)
        took = time.monotonic() - t0
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, r.message)
        self.assertTrue(r.found)
        self.assertGreaterEqual(took, 2.4)
        self.assertEqual(r.nodes_visited, 1)

    def test_c_an_operator_goal_ends_the_search(self):
        self.assertTrue(self.sys.started)
        self.sys.drive_s = 20.0
        from osmag_llm.msg import FindObjectGoal
        states = []
        self.client.send_goal(FindObjectGoal(query='find the kettle'), feedback_cb=lambda fb: states.append(fb.state))
        end = time.monotonic() + 15.0
        while 'NAVIGATING' not in states and time.monotonic() < end:
            time.sleep(0.05)
        self.assertIn('NAVIGATING', states)
        time.sleep(0.5)
        ps = PoseStamped()
        ps.header.frame_id = 'map'
        ps.pose.position.x, ps.pose.orientation.w = 9.0, 1.0
        self.click.publish(ps)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10.0)))
        r = self.client.get_result()
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED, r.message)
        self.assertEqual((r.outcome, r.message), (PREEMPTED, 'operator goal'))


if __name__ == '__main__':
    import rostest
    rostest.rosrun(PKG, NAME, ColdStart)
