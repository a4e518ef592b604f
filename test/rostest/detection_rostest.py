#!/usr/bin/env python3
"""Detection rostest: detection_server against a fake head, a fake camera and the
VisibleObjects test service (detection.test, detection_16uc1.test).

The fake world has a cup 2 m from the robot at bearing 1.4 rad; goals look at pans 0, 0.7, 1.4,
so the cup is in the 3rd view.  Fault cases are switched on through the fake nodes' parameters.
"""
import math
import os
import sys
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from osmag_llm.msg import DetectObjectAction, DetectObjectGoal, DetectObjectResult
from sensor_msgs.msg import Image
from trajectory_msgs.msg import JointTrajectory

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import detection_fake_world as world  # noqa: E402

PKG = 'osmag_llm'
PANS = [0.0, 0.7, 1.4]


class Client(object):
    def __init__(self, name):
        self.client = actionlib.SimpleActionClient(name, DetectObjectAction)
        if not self.client.wait_for_server(rospy.Duration(30.0)):
            raise AssertionError('no action server %s' % name)
        self.feedback = []

    def send(self, obj, pans=PANS, hint=None, timeout_s=20.0):
        goal = DetectObjectGoal(object=obj, pan_angles=pans, timeout_s=timeout_s)
        if hint is not None:
            goal.look_hint.header.frame_id = hint[0]
            goal.look_hint.point.x, goal.look_hint.point.y, goal.look_hint.point.z = hint[1]
        self.feedback = []
        self.client.send_goal(goal, feedback_cb=lambda fb: self.feedback.append(fb))

    def wait(self, timeout=40.0):
        assert self.client.wait_for_result(rospy.Duration(timeout)), 'no result within %.0f s' % timeout
        return self.client.get_state(), self.client.get_result()

    def run(self, *args, **kw):
        self.send(*args, **kw)
        return self.wait()


class DetectionTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.main = Client('detect_object')
        cls.reject = Client('detect_object_reject')
        cls.yolo = Client('detect_object_yolo')
        cls.cup = [o for o in world.objects_in_map(rospy.get_param('/fake_world')) if o['label'] == 'cup'][0]
        cls.debug = []
        cls.depth_encodings = set()
        cls.trajectories = []
        cls._subs = [rospy.Subscriber('/detection_server/debug_image', Image, cls.debug.append),
                     rospy.Subscriber('/head_camera/depth_registered/image_raw', Image,
                                      lambda m: cls.depth_encodings.add(m.encoding)),
                     rospy.Subscriber('/head_controller/command', JointTrajectory, cls.trajectories.append)]
        interface = rospy.get_param('~head_interface', 'auto')
        if interface == 'auto':
            try:
                import control_msgs.msg  # noqa: F401
                interface = 'point_head'
            except ImportError:
                interface = 'trajectory'
        cls.interface = interface

    def setUp(self):
        rospy.set_param('/fake_head/mode', 'normal')
        rospy.set_param('/fake_head/speed', 3.0)
        rospy.set_param('/fake_camera/silent', False)
        rospy.set_param('/visible_objects/fail', False)

    def assert_position(self, res):
        self.assertEqual(res.position.header.frame_id, 'map')
        p = res.position.point
        err = math.sqrt(sum((a - b) ** 2 for a, b in zip((p.x, p.y, p.z), self.cup['position'])))
        rospy.loginfo('detection_rostest: position error %.3f m', err)
        self.assertLess(err, 0.1, 'position (%.3f, %.3f, %.3f) is %.3f m from the cup at %s'
                        % (p.x, p.y, p.z, err, self.cup['position']))

    def test_found_in_the_third_view(self):
        state, res = self.main.run('cup')
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message)
        self.assertTrue(res.found, res.message)
        self.assertEqual(res.outcome, DetectObjectResult.SUCCESS)
        self.assertEqual(res.views_checked, 3)
        self.assert_position(res)
        self.assertGreater(res.box.width, 5)
        self.assertGreater(res.crop.width, res.box.width - 1)
        self.assertEqual(res.crop.encoding, 'rgb8')
        self.assertIn('yes', res.verifier_answer)
        views = sorted(set(fb.view for fb in self.main.feedback if fb.state == 'moving'))
        self.assertEqual(views, [1, 2, 3])
        self.assertTrue(all(fb.views_total == 3 for fb in self.main.feedback))
        pans = [round(fb.pan, 2) for fb in self.main.feedback if fb.state == 'moving']
        self.assertEqual(sorted(set(pans)), PANS)
        # Feedback and result travel on separate topics: feedback published just before the result may reach
        # the client after it, and SimpleActionClient drops feedback of a finished goal.  So the last view's
        # 'verifying' feedback may be missing, but any that arrived must report the one candidate.
        verifying = [fb.candidates for fb in self.main.feedback if fb.state == 'verifying']
        self.assertIn(verifying, ([1], []))
        self.assertEqual(self.depth_encodings, set([rospy.get_param('~depth_encoding')]))
        deadline = time.time() + 3.0
        while not self.debug and time.time() < deadline:
            time.sleep(0.05)
        self.assertTrue(self.debug, 'no ~debug_image')
        if self.interface == 'point_head':   # the head was moved through the PointHead action only
            self.assertEqual(len(self.trajectories), 0)
        else:
            self.assertGreaterEqual(len(self.trajectories), 3)

    def test_look_hint_first(self):
        state, res = self.main.run('cup', [0.0, -0.7], hint=('map', self.cup['position']))
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message)
        self.assertTrue(res.found, res.message)
        self.assertEqual(res.views_checked, 1)
        self.assert_position(res)

    def test_bad_goals_are_refused_before_anything_moves(self):
        # before (issue #13): a NaN look hint became NaN head joint positions; unknown modes were searched as LOOK
        nan, inf = float('nan'), float('inf')
        cases = [dict(hint=('map', (nan, 0.0, 0.0))), dict(hint=('map', (1.0, inf, 0.0))),
                 dict(pans=[0.0, nan]), dict(pans=[1e9]), dict(timeout_s=nan), dict(timeout_s=-1.0),
                 dict(mode='lok')]
        for kw in cases:
            mode = kw.pop('mode', None)
            before = len(self.trajectories)
            if mode is None:
                self.main.send('cup', **kw)
            else:
                goal = DetectObjectGoal(object='cup', mode=mode, pan_angles=PANS, timeout_s=5.0)
                self.main.feedback = []
                self.main.client.send_goal(goal, feedback_cb=lambda fb: self.main.feedback.append(fb))
            state, res = self.main.wait(10.0)
            self.assertEqual(state, GoalStatus.ABORTED, (kw, mode, res.message))
            self.assertEqual(res.outcome, DetectObjectResult.BAD_GOAL, (kw, mode, res.message))
            self.assertIn('bad goal', res.message)
            self.assertEqual((res.views_checked, len(self.main.feedback)), (0, 0), (kw, mode))
            rospy.sleep(0.2)
            self.assertEqual(len(self.trajectories), before, 'the head was commanded for %s' % (kw or mode))

    def test_nowhere_is_not_found_after_all_views(self):
        state, res = self.main.run('teapot')
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message)
        self.assertFalse(res.found)
        self.assertEqual(res.outcome, DetectObjectResult.NOT_FOUND)
        self.assertEqual(res.views_checked, 3)
        self.assertIn('not found in 3 views', res.message)

    def test_verifier_rejects_every_box(self):
        state, res = self.reject.run('cup')
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message)
        self.assertFalse(res.found)
        self.assertEqual(res.outcome, DetectObjectResult.NOT_FOUND)
        self.assertEqual(res.views_checked, 3)
        self.assertIn('rejected by the verifier', res.message)

    def test_camera_silent_is_camera_timeout(self):
        rospy.set_param('/fake_camera/silent', True)
        time.sleep(0.2)
        state, res = self.main.run('cup', [0.0])
        self.assertEqual(state, GoalStatus.ABORTED, res.message)
        self.assertEqual(res.outcome, DetectObjectResult.CAMERA_TIMEOUT, res.message)
        self.assertFalse(res.found)

    def test_head_never_settles_is_head_error(self):
        rospy.set_param('/fake_head/mode', 'jitter')
        state, res = self.main.run('cup', [0.0, 0.7])
        self.assertEqual(state, GoalStatus.ABORTED, res.message)
        self.assertEqual(res.outcome, DetectObjectResult.HEAD_ERROR, res.message)
        self.assertIn('settle', res.message)

    def test_detector_raises_is_detector_error(self):
        rospy.set_param('/visible_objects/fail', True)
        state, res = self.main.run('cup', [0.0])
        self.assertEqual(state, GoalStatus.ABORTED, res.message)
        self.assertEqual(res.outcome, DetectObjectResult.DETECTOR_ERROR, res.message)
        self.assertIn('fake simulator failure', res.message)

    def test_missing_detector_package_is_detector_error(self):
        state, res = self.yolo.run('cup', [0.0])
        self.assertEqual(state, GoalStatus.ABORTED, res.message)
        self.assertEqual(res.outcome, DetectObjectResult.DETECTOR_ERROR, res.message)
        self.assertTrue(any(w in res.message for w in ("'torch'", "'ultralytics'", "'clip'", 'package.xml')),
                        res.message)

    def test_preempt_mid_pan_within_one_second(self):
        self.main.run('teapot', [0.0])                 # head at pan 0
        rospy.set_param('/fake_head/speed', 0.25)      # 1.4 rad then takes 5.6 s
        self.main.send('cup', [0.0, 1.4])
        deadline = time.time() + 10.0
        while time.time() < deadline and not any(fb.view == 2 and fb.state == 'moving' for fb in self.main.feedback):
            time.sleep(0.02)
        self.assertTrue(any(fb.view == 2 for fb in self.main.feedback), 'never started the 2nd view')
        time.sleep(0.5)
        t0 = time.time()
        self.main.client.cancel_goal()
        state, res = self.main.wait(10.0)
        took = time.time() - t0
        self.assertEqual(state, GoalStatus.PREEMPTED, res.message)
        self.assertEqual(res.outcome, DetectObjectResult.PREEMPTED)
        self.assertLess(took, 1.0)


if __name__ == '__main__':
    rospy.init_node('detection_rostest')
    rostest.rosrun(PKG, 'detection_rostest', DetectionTest)
