"""Helpers of the navigator rostests: a move_base client, the robot's pose in osmag, the trajectory, clouds."""
import math
import os
import sys
import threading
import time

import actionlib
import rospkg
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Quaternion
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry, Path
from sensor_msgs import point_cloud2
from std_msgs.msg import Header, String

STATE = {v: k for k, v in GoalStatus.__dict__.items() if isinstance(v, int) and k.isupper()}


# demo map, levels 1;2 (osmag frame): the elevator (way -5005) and the stairs (way -5004, never ridden with
# ~level_change_areas [elevator])
ELEVATOR = (5.0, 11.0, 7.5, 13.5)
STAIRS = (2.0, 11.0, 5.0, 18.0)


class Latest(object):
    """The last std_msgs/String on a topic (osmag/current_level, osmag_sim/level)."""

    def __init__(self, topic):
        self.value = None
        rospy.Subscriber(topic, String, self._cb, queue_size=5)

    def _cb(self, msg):
        self.value = msg.data

    def wait_for(self, want, timeout):
        """The value once it is ``want``, or whatever it is after ``timeout`` s."""
        end = time.monotonic() + timeout
        while time.monotonic() < end and self.value != want and not rospy.is_shutdown():
            time.sleep(0.1)
        return self.value


def demo_map():
    """The demo map, loaded with the Python model (for the stable ids of its semantic nodes)."""
    root = rospkg.RosPack().get_path('osmag_llm')
    sys.path.insert(0, os.path.join(root, 'src'))
    from osmag_llm.map import load_map
    return load_map(os.path.join(root, 'maps', 'demo_building.osm'))


def node_sid(m, room, label):
    for s in m.semantic_nodes.values():
        if s.room and m.areas[s.room].name == room and s.label.split(',')[0].strip() == label:
            return s
    raise KeyError('%s in %s' % (label, room))


class Robot:
    def __init__(self):
        self.tf = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.tf)
        self.client = actionlib.SimpleActionClient('move_base', MoveBaseAction)
        self.lock = threading.Lock()
        self.trajectory = []   # (x, y) in osmag, from tf at every odom message
        self.plans = 0          # non-empty plans received on osmag_navigator/plan
        self.last_plan = None   # the number of poses of the last message on it
        self.twist = (0.0, 0.0)
        rospy.Subscriber('odom', Odometry, self._on_odom, queue_size=50)
        rospy.Subscriber('osmag_navigator/plan', Path, self._on_plan, queue_size=10)

    def wait_ready(self, timeout=30.0):
        if not self.client.wait_for_server(rospy.Duration(timeout)):
            raise RuntimeError('no move_base action server')
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline and self.pose() is None:
            rospy.sleep(0.1)
        if self.pose() is None:
            raise RuntimeError('no tf osmag <- base_link within %.0f s' % timeout)

    def _on_odom(self, msg):
        p = self.pose()
        with self.lock:
            self.twist = (msg.twist.twist.linear.x, msg.twist.twist.angular.z)
            if p is not None:
                self.trajectory.append((p[0], p[1]))

    def _on_plan(self, msg):
        with self.lock:
            self.last_plan = len(msg.poses)
            if msg.poses:
                self.plans += 1

    def plan_cleared(self, timeout=2.0):
        """Whether the last plan message (ours, and the latched one a new subscriber such as rviz gets) is an
        empty path in the grid frame within `timeout` s: the navigator clears ~plan when a goal ends (issue 16)."""
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline and self.last_plan != 0:
            rospy.sleep(0.05)
        if self.last_plan != 0:
            return False
        latched = rospy.wait_for_message('osmag_navigator/plan', Path, timeout)
        return len(latched.poses) == 0 and latched.header.frame_id == 'osmag'

    def pose(self):
        try:
            t = self.tf.lookup_transform('osmag', 'base_link', rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ExtrapolationException, tf2_ros.ConnectivityException):
            return None
        q = t.transform.rotation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        return (t.transform.translation.x, t.transform.translation.y, yaw)

    def send(self, x, y, yaw=0.0, frame='osmag'):
        g = MoveBaseGoal()
        g.target_pose.header.frame_id = frame
        g.target_pose.header.stamp = rospy.Time.now()
        g.target_pose.pose.position.x = x
        g.target_pose.pose.position.y = y
        g.target_pose.pose.orientation = Quaternion(0, 0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))
        with self.lock:
            self.trajectory = []
        self.client.send_goal(g)

    def wait(self, timeout):
        self.client.wait_for_result(rospy.Duration(timeout))
        return self.client.get_state(), self.client.get_goal_status_text()

    def passed_near(self, x, y, radius):
        with self.lock:
            return any(math.hypot(px - x, py - y) <= radius for px, py in self.trajectory)

    def visited(self, x0, y0, x1, y1):
        with self.lock:
            return any(x0 <= px <= x1 and y0 <= py <= y1 for px, py in self.trajectory)


def wall_cloud(frame, sensor_xyz, x0, y0, x1, y1, step=0.05):
    """A vertical wall of points from (x0, y0) to (x1, y1) (osmag), 0.2..1.2 m high, in the sensor frame."""
    sx, sy, sz = sensor_xyz
    n = max(1, int(math.hypot(x1 - x0, y1 - y0) / step))
    pts = []
    for i in range(n + 1):
        t = float(i) / n
        x, y = x0 + t * (x1 - x0), y0 + t * (y1 - y0)
        z = 0.2
        while z <= 1.2:
            pts.append((x - sx, y - sy, z - sz))
            z += 0.1
    h = Header(frame_id=frame, stamp=rospy.Time.now())
    return point_cloud2.create_cloud_xyz32(h, pts)
