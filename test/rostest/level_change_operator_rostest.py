#!/usr/bin/env python3
"""rostest of level_change_operator (level_change_operator.test): request / confirm / cancel / timeout / BAD_GOAL."""
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseWithCovarianceStamped

from osmag_llm.msg import ChangeLevelAction, ChangeLevelGoal, ChangeLevelResult, LevelChangeRequest
from osmag_llm.srv import ConfirmLevelChange, ConfirmLevelChangeRequest

ELEVATOR, STAIRS = '-5005', '-5004'
ELEVATOR_XY = (6.25, 12.25)         # its interior point (osmag); level 2's map = osmag - (1, -2)


class OperatorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('level_change_operator_rostest')
        cls.client = actionlib.SimpleActionClient('change_level', ChangeLevelAction)
        assert cls.client.wait_for_server(rospy.Duration(20.0)), 'no change_level server'
        rospy.wait_for_service('osmag/confirm_level_change', 10.0)
        cls.confirm = rospy.ServiceProxy('osmag/confirm_level_change', ConfirmLevelChange)
        cls.requests, cls.poses = [], []
        rospy.Subscriber('osmag/level_change_request', LevelChangeRequest, cls.requests.append)
        rospy.Subscriber('initialpose', PoseWithCovarianceStamped, cls.poses.append)

    def _request(self, timeout=10.0):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < end:
            if self.requests and self.requests[-1].request_id:
                return self.requests[-1]
            rospy.sleep(0.05)
        self.fail('no level change request published')

    def _answer(self, rid, confirmed):
        req = ConfirmLevelChangeRequest(request_id=rid, confirmed=confirmed)
        return self.confirm(req)

    def test_1_confirmed(self):
        self.client.send_goal(ChangeLevelGoal(connector_area_id=ELEVATOR, from_level='1', to_level='2'))
        r = self._request()
        self.assertEqual((ELEVATOR, '1', '2'), (r.connector_area_id, r.from_level, r.to_level))
        self.assertIn('elevator', r.message)
        self.assertFalse(self._answer('nope', True).success)
        resp = self._answer(r.request_id, True)
        self.assertTrue(resp.success, resp.message)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10.0)))
        res = self.client.get_result()
        self.assertEqual(GoalStatus.SUCCEEDED, self.client.get_state())
        self.assertEqual((ChangeLevelResult.SUCCESS, '2'), (res.outcome, res.level))
        rospy.sleep(0.5)
        self.assertTrue(self.poses, 'no initialpose')
        p = self.poses[-1]
        self.assertEqual('map', p.header.frame_id)
        self.assertAlmostEqual(ELEVATOR_XY[0] - 1.0, p.pose.pose.position.x, delta=0.05)
        self.assertAlmostEqual(ELEVATOR_XY[1] + 2.0, p.pose.pose.position.y, delta=0.05)
        self.assertEqual('', self.requests[-1].request_id, 'the request was not withdrawn')

    def test_2_cancelled(self):
        self.client.send_goal(ChangeLevelGoal(connector_area_id=ELEVATOR, from_level='2', to_level='1'))
        r = self._request()
        self.assertTrue(self._answer(r.request_id, False).success)
        self.client.wait_for_result(rospy.Duration(10.0))
        self.assertEqual(GoalStatus.ABORTED, self.client.get_state())
        self.assertEqual(ChangeLevelResult.CANCELLED, self.client.get_result().outcome)

    def test_3_timeout(self):
        self.client.send_goal(ChangeLevelGoal(connector_area_id=ELEVATOR, from_level='1', to_level='2', timeout_s=1.0))
        self.client.wait_for_result(rospy.Duration(10.0))
        res = self.client.get_result()
        self.assertEqual(ChangeLevelResult.TIMEOUT, res.outcome, res.message)
        self.assertIn('within 1 s', res.message)

    def test_4_stairs_refused(self):
        self.client.send_goal(ChangeLevelGoal(connector_area_id=STAIRS, from_level='1', to_level='2'))
        self.client.wait_for_result(rospy.Duration(10.0))
        res = self.client.get_result()
        self.assertEqual(ChangeLevelResult.BAD_GOAL, res.outcome)
        self.assertIn("'stairs' is not allowed", res.message)


if __name__ == '__main__':
    rostest.rosrun('osmag_llm', 'level_change_operator_rostest', OperatorTest)
