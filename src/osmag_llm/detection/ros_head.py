"""Head interfaces (osmag_llm.detection.interfaces.Head) for ROS:

``PointHeadHead``
    ``control_msgs/PointHeadAction`` (Fetch's ``head_controller/point_head``): each view is a
    3D target ``look_distance`` m away at bearing ``pan``, ``target_height`` m high (or the look
    hint itself).  control_msgs is imported only here (Debian does not package it).
``TrajectoryHead``
    ``trajectory_msgs/JointTrajectory`` for the pan / tilt joints on ``command_topic``;
    settled = ``joint_states`` within ``settle_tolerance`` and slower than ``settle_velocity``
    for ``settle_time_s``.
``BaseRotationHead``
    for robots without a pan head: turns the robot with ``cmd_vel`` (yaw from tf
    ``odom_frame -> base_frame``); a view's pan is the yaw offset from the heading at the goal's
    start.
``FixedHead``
    a fixed camera: a single view.

:func:`make_head` picks one from ``head/interface`` (``auto``: PointHead when control_msgs is
importable and the action server answers within ``point_head_wait_s``, else trajectory).
"""
import math
import threading
import time

import rospy

from osmag_llm.detection import outcome as oc
from osmag_llm.detection.interfaces import Head
from osmag_llm.detection.schedule import View, clamp
from osmag_llm.detection.settle import SettleDetector
from osmag_llm.pose import wrap_angle as _wrap, yaw_of

from .ros_tf import lookup, transform_point


class JointStates(object):
    """Latest position / velocity / stamp of the joints on a JointState topic."""

    def __init__(self, topic, joints):
        from sensor_msgs.msg import JointState
        self.topic = topic
        self.joints = list(joints)
        self._lock = threading.Condition()
        self._state = {}
        self.stamp = None
        self._sub = rospy.Subscriber(topic, JointState, self._on_msg, queue_size=20)

    def _on_msg(self, msg):
        with self._lock:
            found = False
            for i, name in enumerate(msg.name):
                if name in self.joints:
                    pos = msg.position[i] if i < len(msg.position) else float('nan')
                    vel = msg.velocity[i] if i < len(msg.velocity) else None
                    self._state[name] = (pos, vel)
                    found = True
            if found:
                self.stamp = msg.header.stamp.to_sec() if not msg.header.stamp.is_zero() else rospy.get_time()
                self._lock.notify_all()

    def get(self):
        """``(stamp, {joint: (position, velocity or None)})`` (stamp None before the first message)."""
        with self._lock:
            return self.stamp, dict(self._state)

    def wait_next(self, timeout_s):
        with self._lock:
            last = self.stamp
            self._lock.wait(timeout_s)
            return self.stamp is not None and self.stamp != last

    def close(self):
        self._sub.unregister()


def _wait_settled(states, targets, cfg, timeout_s, should_stop, what, still_only=False):
    """Block until the joints of ``targets`` ({joint: position}) settle; returns the settle stamp.
    ``still_only``: only the velocities count (the target positions are unknown)."""
    det = SettleDetector(float('inf') if still_only else cfg['settle_tolerance'], cfg['settle_velocity'],
                         cfg['settle_time_s'])
    deadline = time.monotonic() + timeout_s
    last_stamp = None
    while True:
        if should_stop():
            raise oc.Preempted('stopped while moving the head')
        stamp, state = states.get()
        if stamp is not None and stamp != last_stamp and all(j in state for j in targets):
            last_stamp = stamp
            errs = [state[j][0] - targets[j] for j in targets]
            vels = [state[j][1] for j in targets]
            if det.update(stamp, errs, None if any(v is None for v in vels) else vels):
                return stamp
        if time.monotonic() >= deadline or rospy.is_shutdown():
            if stamp is None or not all(j in state for j in targets):
                raise oc.HeadError('no joint_states for %s on %s within %.1f s'
                                   % (', '.join(targets), states.topic, timeout_s))
            now = ', '.join('%s %.3f (target %.3f)' % (j, state[j][0], targets[j]) for j in targets)
            raise oc.HeadError('%s did not settle within %.1f s: %s' % (what, timeout_s, now))
        states.wait_next(0.05)


class _RosHead(Head):

    def __init__(self, cfg, tf_buffer, base_frame):
        self.cfg = cfg
        self.tf_buffer = tf_buffer
        self.base_frame = base_frame

    def limits(self):
        return tuple(self.cfg['pan_limits'])

    def default_tilt(self):
        c = self.cfg
        if c['fixed_tilt']:
            return clamp(c['tilt'], c['tilt_limits'])
        return clamp(math.atan2(c['head_height'] - c['target_height'], c['look_distance']), c['tilt_limits'])

    def point_in_base(self, frame_id, xyz, stamp=0.0):
        if not frame_id or frame_id == self.base_frame:
            return tuple(float(c) for c in xyz)
        return transform_point(lookup(self.tf_buffer, self.base_frame, frame_id, stamp, 0.5), xyz)

    def view_for_point(self, frame_id, xyz, stamp=0.0):
        x, y, z = self.point_in_base(frame_id, xyz, stamp)
        d = math.hypot(x, y)
        tilt = clamp(math.atan2(self.cfg['head_height'] - z, max(d, 1e-3)), self.cfg['tilt_limits'])
        return View(math.atan2(y, x), tilt, (self.base_frame, (x, y, z)), 'look_hint')


class TrajectoryHead(_RosHead):
    name = 'trajectory'

    def __init__(self, cfg, tf_buffer, base_frame='base_link'):
        super(TrajectoryHead, self).__init__(cfg, tf_buffer, base_frame)
        from trajectory_msgs.msg import JointTrajectory
        self._pub = rospy.Publisher(cfg['command_topic'], JointTrajectory, queue_size=1)
        self.states = JointStates(cfg['joint_states_topic'], [cfg['pan_joint'], cfg['tilt_joint']])

    def current_pan(self):
        _, state = self.states.get()
        return state.get(self.cfg['pan_joint'], (0.0, None))[0]

    def _command(self, pan, tilt):
        from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
        traj = JointTrajectory()
        traj.joint_names = [self.cfg['pan_joint'], self.cfg['tilt_joint']]
        pt = JointTrajectoryPoint(positions=[pan, tilt], velocities=[0.0, 0.0])
        pt.time_from_start = rospy.Duration(self.cfg['move_duration_s'])
        traj.points = [pt]
        self._pub.publish(traj)

    def move_to(self, view, timeout_s, should_stop):
        c = self.cfg
        pan = clamp(view.pan, c['pan_limits'])
        tilt = clamp(view.tilt, c['tilt_limits']) if view.tilt is not None else self.default_tilt()
        end = time.monotonic() + min(1.0, timeout_s)
        while self._pub.get_num_connections() == 0 and time.monotonic() < end and not should_stop():
            time.sleep(0.02)
        if self._pub.get_num_connections() == 0:
            raise oc.HeadError('nothing subscribes to the head command topic %s'
                               % rospy.resolve_name(c['command_topic']))
        self._command(pan, tilt)
        return _wait_settled(self.states, {c['pan_joint']: pan, c['tilt_joint']: tilt}, c,
                             max(0.0, timeout_s), should_stop, 'the head (pan %.2f, tilt %.2f)' % (pan, tilt))

    def close(self):
        self._pub.unregister()
        self.states.close()


class PointHeadHead(_RosHead):
    name = 'point_head'

    def __init__(self, cfg, tf_buffer, base_frame='base_link', wait_s=None):
        super(PointHeadHead, self).__init__(cfg, tf_buffer, base_frame)
        try:
            from control_msgs.msg import PointHeadAction  # noqa: F401 (optional package)
        except ImportError as exc:
            raise oc.HeadError('head/interface point_head needs the ROS package control_msgs (%s)' % exc)
        import actionlib
        self._client = actionlib.SimpleActionClient(cfg['point_head_action'], PointHeadAction)
        wait = cfg['point_head_wait_s'] if wait_s is None else wait_s
        if not self._client.wait_for_server(rospy.Duration(max(0.01, wait))):
            raise oc.HeadError('no PointHead action server %s within %.1f s'
                               % (rospy.resolve_name(cfg['point_head_action']), wait))
        self.states = JointStates(cfg['joint_states_topic'], [cfg['pan_joint'], cfg['tilt_joint']])

    def current_pan(self):
        _, state = self.states.get()
        return state.get(self.cfg['pan_joint'], (0.0, None))[0]

    def target_of(self, view):
        """``(frame_id, (x, y, z))`` the head is pointed at for ``view``."""
        if view.target is not None:
            return view.target
        c = self.cfg
        d = c['look_distance']
        z = c['target_height'] if view.tilt is None and not c['fixed_tilt'] else \
            c['head_height'] - d * math.tan(view.tilt if view.tilt is not None else c['tilt'])
        return self.base_frame, (d * math.cos(view.pan), d * math.sin(view.pan), z)

    def move_to(self, view, timeout_s, should_stop):
        import actionlib
        from control_msgs.msg import PointHeadGoal
        c = self.cfg
        frame, (x, y, z) = self.target_of(view)
        goal = PointHeadGoal()
        goal.target.header.frame_id = frame
        goal.target.point.x, goal.target.point.y, goal.target.point.z = x, y, z
        goal.min_duration = rospy.Duration(c['min_duration_s'])
        goal.max_velocity = c['max_velocity']
        if c['pointing_frame']:
            goal.pointing_frame = c['pointing_frame']
            goal.pointing_axis.x = 1.0
        deadline = time.monotonic() + timeout_s
        self._client.send_goal(goal)
        done_states = (actionlib.GoalStatus.SUCCEEDED, actionlib.GoalStatus.ABORTED, actionlib.GoalStatus.REJECTED,
                       actionlib.GoalStatus.PREEMPTED, actionlib.GoalStatus.RECALLED, actionlib.GoalStatus.LOST)
        while True:
            state = self._client.get_state()
            if state in done_states:
                break
            if should_stop():
                self._client.cancel_goal()
                raise oc.Preempted('stopped while pointing the head')
            if time.monotonic() >= deadline:
                self._client.cancel_goal()
                raise oc.HeadError('the head did not reach and settle at the PointHead target within %.1f s'
                                   % timeout_s)
            time.sleep(0.02)
        if state != actionlib.GoalStatus.SUCCEEDED:
            raise oc.HeadError('PointHead goal ended %s: %s' % (actionlib.GoalStatus.to_string(state),
                                                                self._client.get_goal_status_text()))
        stamp, _ = self.states.get()
        if stamp is None:     # no joint_states: trust the controller, wait the settle time
            end = time.monotonic() + c['settle_time_s']
            while time.monotonic() < end:
                if should_stop():
                    raise oc.Preempted('stopped while the head settles')
                time.sleep(0.02)
            return rospy.get_time()
        return _wait_settled(self.states, {c['pan_joint']: 0.0, c['tilt_joint']: 0.0}, c,
                             max(0.5, deadline - time.monotonic()), should_stop, 'the head', still_only=True)

    def close(self):
        self.states.close()


def _yaw(tf):
    return yaw_of(tf.transform.rotation)


class BaseRotationHead(_RosHead):
    """Rotates the whole robot: pan = yaw offset from the heading when the goal started."""

    name = 'base'

    def __init__(self, cfg, tf_buffer, base_frame='base_link'):
        super(BaseRotationHead, self).__init__(cfg, tf_buffer, base_frame)
        from geometry_msgs.msg import Twist
        self._twist = Twist
        self._pub = rospy.Publisher(cfg['cmd_vel_topic'], Twist, queue_size=1)
        self._start_yaw = None

    def limits(self):
        return (-math.pi, math.pi)

    def _yaw_now(self):
        return _yaw(lookup(self.tf_buffer, self.cfg['odom_frame'], self.base_frame, 0.0, 0.5))

    def begin_goal(self):
        """Called at the start of each goal: pans are relative to this heading."""
        try:
            self._start_yaw = self._yaw_now()
        except oc.TfError:
            self._start_yaw = None

    def current_pan(self):
        if self._start_yaw is None:
            return 0.0
        try:
            return _wrap(self._yaw_now() - self._start_yaw)
        except oc.TfError:
            return 0.0

    def view_for_point(self, frame_id, xyz, stamp=0.0):
        v = super(BaseRotationHead, self).view_for_point(frame_id, xyz, stamp)
        return View(_wrap(v.pan + self.current_pan()), v.tilt, v.target, v.source)

    def _stop(self):
        self._pub.publish(self._twist())

    def move_to(self, view, timeout_s, should_stop):
        c = self.cfg
        if self._start_yaw is None:
            self._start_yaw = self._yaw_now()
        target = _wrap(self._start_yaw + view.pan)
        det = SettleDetector(c['settle_tolerance'], c['settle_velocity'], c['settle_time_s'])
        deadline = time.monotonic() + timeout_s
        try:
            while True:
                if should_stop():
                    raise oc.Preempted('stopped while turning the robot')
                yaw = self._yaw_now()
                err = _wrap(yaw - target)
                now = rospy.get_time()
                if det.update(now, [err]):
                    return now
                cmd = self._twist()
                if abs(err) > c['settle_tolerance'] / 2.0:
                    cmd.angular.z = max(-c['max_yaw_rate'], min(c['max_yaw_rate'], -c['yaw_gain'] * err))
                self._pub.publish(cmd)
                if time.monotonic() >= deadline or rospy.is_shutdown():
                    raise oc.HeadError('the robot did not settle at yaw offset %.2f within %.1f s (off by %.3f rad)'
                                       % (view.pan, timeout_s, err))
                time.sleep(0.05)
        finally:
            self._stop()

    def close(self):
        self._pub.unregister()


class FixedHead(Head):
    """A camera that cannot turn: one view, settled at once."""

    name = 'none'

    def limits(self):
        return (0.0, 0.0)

    def view_for_point(self, frame_id, xyz, stamp=0.0):
        return View(0.0, None, (frame_id, tuple(xyz)), 'look_hint')

    def move_to(self, view, timeout_s, should_stop):
        return rospy.get_time()


class FailingHead(Head):
    """Stands in when the configured head could not be built: every goal ends HEAD_ERROR."""

    name = 'failed'

    def __init__(self, error):
        self.error = error

    def view_for_point(self, frame_id, xyz, stamp=0.0):
        raise oc.HeadError(self.error)

    def move_to(self, view, timeout_s, should_stop):
        raise oc.HeadError(self.error)


def make_head(head_cfg, tf_buffer, base_frame='base_link'):
    interface = head_cfg['interface']
    if interface == 'none':
        return FixedHead()
    if interface == 'base':
        return BaseRotationHead(head_cfg, tf_buffer, base_frame)
    if interface == 'trajectory':
        return TrajectoryHead(head_cfg, tf_buffer, base_frame)
    try:
        return PointHeadHead(head_cfg, tf_buffer, base_frame)
    except oc.HeadError as exc:
        if interface == 'point_head':
            raise
        rospy.loginfo('detection: %s; using the JointTrajectory head on %s', exc,
                      rospy.resolve_name(head_cfg['command_topic']))
        return TrajectoryHead(head_cfg, tf_buffer, base_frame)
