"""``level_change_operator``: the real robot's ``change_level`` action server (osmag_llm/ChangeLevel), asking an
operator (logic: :mod:`.operator`; topics, service and parameters: docs/navigation.md).

Goal -> the robot is stopped, ``osmag/level_change_request`` (latched) asks the operator, feedback
WAITING_FOR_OPERATOR; ``osmag/confirm_level_change`` answers.  Confirmed -> RELOCALIZING: the level's ``map -> osmag``
(``~map_to_osmag_levels``) is published, the initial pose goes out on ``initialpose`` (or ``~relocalization_service``
is called), ``osmag/set_level`` makes the map server follow -> SUCCESS.  Cancelled / timeout / preempted -> the
named outcome.
"""
import itertools
import sys
import threading

import rospy

from osmag_llm.pose import quaternion_from_yaw, yaw_of

from . import connectors as lc
from .operator import OperatorRequest, Transform2D, parse_level_transforms, relocalization_pose

NODE_NAME = 'level_change_operator'


class _Fatal(Exception):
    pass


def _p(name, default):
    return rospy.get_param('~' + name, default)


class OperatorNode(object):

    def __init__(self):
        import actionlib
        import tf2_ros
        from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
        from osmag_llm.msg import ChangeLevelAction, LevelChangeRequest
        from osmag_llm.srv import ConfirmLevelChange
        from std_msgs.msg import String
        from osmag_llm.map import load_map
        from osmag_llm.ros_params import osmag_file
        map_file = osmag_file()
        if not map_file:
            raise _Fatal('~osmag_file is empty: the osmAG map of the connectors is needed')
        try:
            self.map = load_map(map_file)
        except Exception as exc:  # noqa: BLE001 - MapError and friends: one line
            raise _Fatal('cannot load ~osmag_file %s: %s' % (map_file, exc))
        try:
            self.usages = lc.parse_usages(_p('level_change_areas', list(lc.DEFAULT_LEVEL_CHANGE_AREAS)))
            self.levels_tf = parse_level_transforms(_p('map_to_osmag_levels', {}),
                                                    rospy.resolve_name('~map_to_osmag_levels'))
            d = _p('map_to_osmag', {}) or {}
            self.default_tf = parse_level_transforms({'_': d}, rospy.resolve_name('~map_to_osmag'))['_'] \
                if d else Transform2D()
        except ValueError as exc:
            raise _Fatal(str(exc))
        self.timeout_s = float(_p('operator_timeout_s', 600.0))
        if not self.timeout_s > 0.0:
            raise _Fatal('~operator_timeout_s must be > 0, not %r' % self.timeout_s)
        self.map_frame = str(_p('map_frame', 'map'))
        self.osmag_frame = str(_p('osmag_frame', 'osmag'))
        self.reloc_service = str(_p('relocalization_service', '') or '')
        self.set_level_service = str(_p('set_level_service', 'osmag/set_level') or '')
        self.level = ''
        self.lock = threading.Lock()
        self.pending = None         # type: OperatorRequest
        self.ids = itertools.count(1)
        self.cmd_pub = rospy.Publisher(str(_p('cmd_vel_topic', 'cmd_vel')), Twist, queue_size=1)
        self.pose_pub = rospy.Publisher(str(_p('initialpose_topic', 'initialpose')), PoseWithCovarianceStamped,
                                        queue_size=1, latch=True)
        self.req_pub = rospy.Publisher(str(_p('request_topic', 'osmag/level_change_request')), LevelChangeRequest,
                                       queue_size=1, latch=True)
        self.static_tfb = tf2_ros.StaticTransformBroadcaster()
        rospy.Subscriber(str(_p('level_topic', 'osmag/current_level')), String, self._on_level, queue_size=1)
        self.srv = rospy.Service(str(_p('confirm_service', 'osmag/confirm_level_change')), ConfirmLevelChange,
                                 self._on_confirm)
        self.req_pub.publish(LevelChangeRequest())          # no request pending
        self.server = actionlib.SimpleActionServer(str(_p('action', 'change_level')), ChangeLevelAction,
                                                   execute_cb=self._execute, auto_start=False)
        self.server.start()
        rospy.loginfo('level_change_operator: %s: connectors %s; operator timeout %.0f s; confirm on %s',
                      map_file, ', '.join(a.label() for a in lc.connector_areas(self.map, self.usages)) or 'none',
                      self.timeout_s, self.srv.resolved_name)

    def _on_level(self, msg):
        self.level = msg.data.strip()

    # ------------------------------------------------------------------ the operator's answer
    def _on_confirm(self, req):
        from osmag_llm.srv import ConfirmLevelChangeResponse
        pose = None
        if req.initial_pose.header.frame_id:
            p = req.initial_pose.pose.pose
            pose = (req.initial_pose.header.frame_id, p.position.x, p.position.y, yaw_of(p.orientation))
        with self.lock:
            if self.pending is None:
                return ConfirmLevelChangeResponse(success=False, message='no level change request is pending')
            ok, msg = self.pending.answer(req.request_id, bool(req.confirmed), pose, rospy.get_time())
        rospy.loginfo('level_change_operator: %s', msg)
        return ConfirmLevelChangeResponse(success=ok, message=msg)

    # ------------------------------------------------------------------ the action
    def _result(self, outcome, message, level, xy=None):
        from osmag_llm.msg import ChangeLevelResult
        r = ChangeLevelResult(outcome=outcome, message=message, level=level)
        r.arrival_pose.header.frame_id = self.osmag_frame
        r.arrival_pose.header.stamp = rospy.Time.now()
        r.arrival_pose.pose.orientation.w = 1.0
        if xy is not None:
            r.arrival_pose.pose.position.x, r.arrival_pose.pose.position.y = xy
        return r

    def _end(self, outcome, message, level, xy=None):
        from osmag_llm.msg import LevelChangeRequest
        with self.lock:
            self.pending = None
        self.req_pub.publish(LevelChangeRequest())          # request_id '' = nothing pending
        r = self._result(outcome, message, level, xy)
        if outcome == lc.SUCCESS:
            rospy.loginfo('level_change_operator: %s', message)
            self.server.set_succeeded(r, message)
        elif outcome == lc.PREEMPTED:
            self.server.set_preempted(r, message)
        else:
            rospy.logwarn('level_change_operator: %s: %s', lc.OUTCOME_NAMES[outcome], message)
            self.server.set_aborted(r, message)

    def _execute(self, goal):
        from geometry_msgs.msg import Twist
        from osmag_llm.msg import ChangeLevelFeedback, LevelChangeRequest
        here = self.level or goal.from_level
        try:
            area = lc.check_goal(self.map, self.usages, goal.connector_area_id, goal.from_level, goal.to_level, None,
                                 here)
        except lc.LevelChangeRefused as exc:
            self.server.set_aborted(self._result(exc.outcome, str(exc), here), str(exc))
            return
        to_level = lc.target_level_name(self.map, goal.to_level)
        timeout = float(goal.timeout_s) if goal.timeout_s > 0 else self.timeout_s
        self.cmd_pub.publish(Twist())                       # the robot stops for the operator
        req = OperatorRequest('lc%d' % next(self.ids), area, here, to_level, timeout, rospy.get_time())
        with self.lock:
            self.pending = req
        m = LevelChangeRequest(request_id=req.request_id, connector_area_id=area.id, connector_name=area.name,
                               from_level=here, to_level=to_level, timeout_s=timeout, message=req.instruction())
        m.header.stamp = rospy.Time.now()
        m.header.frame_id = self.osmag_frame
        self.req_pub.publish(m)
        rospy.loginfo('level_change_operator: %s', req.instruction())
        rate = rospy.Rate(10.0)
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                return self._end(lc.PREEMPTED, 'preempted while waiting for the operator', here)
            with self.lock:
                outcome = req.poll(rospy.get_time())
            if outcome is not None:
                break
            self.server.publish_feedback(ChangeLevelFeedback(state=lc.WAITING_FOR_OPERATOR,
                                                             elapsed_s=req.elapsed(rospy.get_time())))
            rate.sleep()
        if req.outcome != lc.SUCCESS:
            return self._end(req.outcome, req.message, here)
        self.server.publish_feedback(ChangeLevelFeedback(state=lc.RELOCALIZING,
                                                         elapsed_s=req.elapsed(rospy.get_time())))
        why = self._relocalize(req, area, to_level)
        if why:
            return self._end(lc.FAILED, why, here)
        return self._end(lc.SUCCESS, 'on level %s through %s (%s)' % (to_level, area.label(), req.message), to_level,
                         lc.arrival_point(area))

    def _relocalize(self, req, area, to_level):
        """'' or why relocalization / the level switch failed."""
        from geometry_msgs.msg import PoseWithCovarianceStamped
        t = self.levels_tf.get(to_level)
        if t is not None:                                   # this level's map -> osmag
            from geometry_msgs.msg import TransformStamped
            ox, oy, oyaw = t.osmag_to_map(0.0, 0.0, 0.0)    # pose of the osmag frame in map
            ts = TransformStamped()
            ts.header.stamp = rospy.Time.now()
            ts.header.frame_id, ts.child_frame_id = self.map_frame, self.osmag_frame
            ts.transform.translation.x, ts.transform.translation.y = ox, oy
            q = quaternion_from_yaw(oyaw)
            r = ts.transform.rotation
            r.x, r.y, r.z, r.w = q
            self.static_tfb.sendTransform(ts)
        if req.initial_pose is not None:
            frame, x, y, yaw = req.initial_pose
        else:
            frame = self.map_frame
            x, y, yaw = relocalization_pose(area, to_level, self.levels_tf, self.default_tf)
        ip = PoseWithCovarianceStamped()
        ip.header.stamp, ip.header.frame_id = rospy.Time.now(), frame
        ip.pose.pose.position.x, ip.pose.pose.position.y = x, y
        q = quaternion_from_yaw(yaw)
        o = ip.pose.pose.orientation
        o.x, o.y, o.z, o.w = q
        ip.pose.covariance[0] = ip.pose.covariance[7] = 0.25
        ip.pose.covariance[35] = 0.07
        self.pose_pub.publish(ip)
        if self.reloc_service:
            from std_srvs.srv import Empty
            try:
                rospy.wait_for_service(self.reloc_service, 5.0)
                rospy.ServiceProxy(self.reloc_service, Empty)()
            except (rospy.ROSException, rospy.ServiceException) as exc:
                return 'relocalization service %s failed: %s' % (self.reloc_service, exc)
        if self.set_level_service:
            from osmag_llm.srv import SetLevel
            try:
                rospy.wait_for_service(self.set_level_service, 5.0)
                resp = rospy.ServiceProxy(self.set_level_service, SetLevel)(to_level)
            except (rospy.ROSException, rospy.ServiceException) as exc:
                return 'level switch through %s failed: %s' % (self.set_level_service, exc)
            if not resp.success:
                return '%s refused level %s: %s' % (self.set_level_service, to_level, resp.message)
        return ''


def main(argv=None):
    rospy.init_node(NODE_NAME)
    try:
        OperatorNode()
    except _Fatal as exc:
        rospy.logfatal('level_change_operator: %s', exc)
        return 1
    rospy.spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
