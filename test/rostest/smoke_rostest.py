#!/usr/bin/env python3
"""Smoke rostest: every generated osmag_llm message / service / action type imports, and a
rospy publisher / subscriber and service round trip through smoke_echo.py works."""
import glob
import importlib
import os
import threading
import unittest

import rospkg
import rospy
import rostest

PKG = 'osmag_llm'


class SmokeTest(unittest.TestCase):

    def test_generated_types_import(self):
        root = rospkg.RosPack().get_path(PKG)
        names = {'msg': [], 'srv': []}
        for path in glob.glob(os.path.join(root, 'msg', '*.msg')):
            names['msg'].append(os.path.basename(path)[:-4])
        for path in glob.glob(os.path.join(root, 'srv', '*.srv')):
            names['srv'].append(os.path.basename(path)[:-4])
        for path in glob.glob(os.path.join(root, 'action', '*.action')):
            base = os.path.basename(path)[:-7]
            names['msg'] += [base + s for s in ('Action', 'ActionGoal', 'ActionResult', 'ActionFeedback',
                                                'Goal', 'Result', 'Feedback')]
        self.assertTrue(names['msg'], 'no message files found under %s' % root)
        for kind, types in names.items():
            module = importlib.import_module('%s.%s' % (PKG, kind))
            for name in types:
                cls = getattr(module, name)
                self.assertEqual(cls._type, '%s/%s' % (PKG, name))

    def test_pub_sub_round_trip(self):
        from osmag_llm.msg import ResponseNode
        got = []
        done = threading.Event()

        def on_out(msg):
            got.append(msg)
            done.set()

        sub = rospy.Subscriber('smoke/out', ResponseNode, on_out)
        pub = rospy.Publisher('smoke/in', ResponseNode, queue_size=10)
        msg = ResponseNode(node_id='n1', rank=1)
        msg.position.header.frame_id = 'osmag'
        msg.position.point.x = 2.5
        deadline = rospy.Time.now() + rospy.Duration(20.0)
        while not done.is_set() and rospy.Time.now() < deadline and not rospy.is_shutdown():
            pub.publish(msg)  # repeat until the echo node is connected both ways
            done.wait(0.2)
        sub.unregister()
        self.assertTrue(got, 'no echo on smoke/out within 20 s')
        self.assertEqual(got[0].node_id, 'n1')
        self.assertEqual(got[0].rank, 2)
        self.assertAlmostEqual(got[0].position.point.x, 2.5)

    def test_service_round_trip(self):
        from osmag_llm.srv import RetrieveNodes
        rospy.wait_for_service('smoke_echo/retrieve', timeout=20.0)
        call = rospy.ServiceProxy('smoke_echo/retrieve', RetrieveNodes)
        res = call(query='cup')
        self.assertEqual(len(res.nodes), 1)
        self.assertEqual(res.nodes[0].label, 'cup')
        self.assertEqual(res.message, 'echo: cup')


if __name__ == '__main__':
    rospy.init_node('smoke_rostest')
    rostest.rosrun(PKG, 'smoke_rostest', SmokeTest)
