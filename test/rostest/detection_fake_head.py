#!/usr/bin/env python3
"""Fake Fetch head for the detection rostests: follows trajectory_msgs/JointTrajectory commands
on /head_controller/command at ~speed rad/s, publishes /joint_states and the tf chain
map -> base_link -> head_pan_link -> head_tilt_link -> head_camera_rgb_optical_frame, and (when
control_msgs is importable) serves head_controller/point_head.

Parameters read every cycle (the test changes them): ~mode normal | stuck (never moves) |
jitter (oscillates around the target, never settles), ~speed (rad/s).
~base_mode (read at start): the robot turns in place following /cmd_vel (odom -> base_link is
then published at 50 Hz with the integrated yaw; the head stays where it is commanded).
"""
import math
import threading

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

HEAD_HEIGHT = 1.1


def quat(roll, pitch, yaw):
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def tf_msg(parent, child, xyz, q, stamp):
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id, t.header.stamp = parent, child, stamp
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = q
    return t


class FakeHead(object):

    def __init__(self):
        world = rospy.get_param('/fake_world', {})
        r = world.get('robot', {})
        self.lock = threading.Lock()
        self.pos = [0.0, 0.0]
        self.vel = [0.0, 0.0]
        self.target = [0.0, 0.0]
        self.t = 0.0
        self.base_mode = bool(rospy.get_param('~base_mode', False))
        self.robot = (float(r.get('x', 0)), float(r.get('y', 0)))
        self.yaw = float(r.get('yaw', 0))
        self.yaw_rate = 0.0
        self.static = tf2_ros.StaticTransformBroadcaster()
        now = rospy.Time.now()
        static = [tf_msg('map', 'odom', (0.0, 0.0, 0.0), (0, 0, 0, 1), now),
                  tf_msg('head_tilt_link', 'head_camera_rgb_optical_frame', (0.05, 0.0, 0.0),
                         quat(-math.pi / 2, 0, -math.pi / 2), now)]
        if not self.base_mode:
            static.append(tf_msg('odom', 'base_link', self.robot + (0.0,), quat(0, 0, self.yaw), now))
        self.static.sendTransform(static)
        if self.base_mode:
            from geometry_msgs.msg import Twist
            rospy.Subscriber('/cmd_vel', Twist, self.on_cmd_vel, queue_size=5)
        self.tfb = tf2_ros.TransformBroadcaster()
        self.js = rospy.Publisher('/joint_states', JointState, queue_size=10)
        rospy.Subscriber('/head_controller/command', JointTrajectory, self.on_command, queue_size=5)
        self.tf_buffer = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.tf_buffer)
        self.start_point_head()

    def on_command(self, msg):
        if not msg.points:
            return
        with self.lock:
            for name, p in zip(msg.joint_names, msg.points[-1].positions):
                if name == 'head_pan_joint':
                    self.target[0] = p
                elif name == 'head_tilt_joint':
                    self.target[1] = p

    def on_cmd_vel(self, msg):
        with self.lock:
            self.yaw_rate = max(-2.0, min(2.0, msg.angular.z))

    def start_point_head(self):
        try:
            from control_msgs.msg import PointHeadAction
        except ImportError:
            rospy.loginfo('fake head: control_msgs not importable, no point_head server')
            return
        import actionlib
        self.ph = actionlib.SimpleActionServer('/head_controller/point_head', PointHeadAction,
                                               execute_cb=self.on_point_head, auto_start=False)
        self.ph.start()

    def on_point_head(self, goal):
        from tf2_geometry_msgs import do_transform_point
        try:
            tf = self.tf_buffer.lookup_transform('base_link', goal.target.header.frame_id or 'base_link',
                                                 rospy.Time(0), rospy.Duration(1.0))
            p = do_transform_point(goal.target, tf).point
        except Exception as exc:  # noqa: BLE001
            self.ph.set_aborted(text='cannot transform the target: %s' % exc)
            return
        pan = math.atan2(p.y, p.x)
        tilt = math.atan2(HEAD_HEIGHT - p.z, math.hypot(p.x, p.y))
        with self.lock:
            self.target = [pan, tilt]
        rate = rospy.Rate(50)
        while not rospy.is_shutdown():
            if self.ph.is_preempt_requested():
                self.ph.set_preempted()
                return
            with self.lock:
                done = all(abs(a - b) < 0.01 for a, b in zip(self.pos, self.target))
            if done and rospy.get_param('~mode', 'normal') == 'normal':
                self.ph.set_succeeded()
                return
            rate.sleep()

    def step(self, dt):
        mode = rospy.get_param('~mode', 'normal')
        speed = float(rospy.get_param('~speed', 3.0))
        with self.lock:
            self.t += dt
            for i in range(2):
                old = self.pos[i]
                if mode == 'stuck':
                    pass
                elif mode == 'jitter':
                    self.pos[i] = self.target[i] + 0.08 * math.sin(self.t * 2 * math.pi * 3.0)
                else:
                    err = self.target[i] - self.pos[i]
                    self.pos[i] += max(-speed * dt, min(speed * dt, err))
                self.vel[i] = (self.pos[i] - old) / dt
            self.yaw += self.yaw_rate * dt
            return list(self.pos), list(self.vel)

    def spin(self):
        hz = 50.0
        rate = rospy.Rate(hz)
        while not rospy.is_shutdown():
            pos, vel = self.step(1.0 / hz)
            now = rospy.Time.now()
            js = JointState()
            js.header.stamp = now
            js.name = ['head_pan_joint', 'head_tilt_joint']
            js.position, js.velocity = pos, vel
            self.js.publish(js)
            tfs = [tf_msg('base_link', 'head_pan_link', (0.0, 0.0, HEAD_HEIGHT), quat(0, 0, pos[0]), now),
                   tf_msg('head_pan_link', 'head_tilt_link', (0.0, 0.0, 0.0), quat(0, pos[1], 0), now)]
            if self.base_mode:
                with self.lock:
                    yaw = self.yaw
                tfs.append(tf_msg('odom', 'base_link', self.robot + (0.0,), quat(0, 0, yaw), now))
            self.tfb.sendTransform(tfs)
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


if __name__ == '__main__':
    rospy.init_node('fake_head')
    FakeHead().spin()
