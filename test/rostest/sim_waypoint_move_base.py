#!/usr/bin/env python3
"""Stand-in ``move_base`` for the simulation rostests when ``osmag_navigator`` (issue 7) is not built: a
move_base_msgs/MoveBaseAction server that routes over the osmAG passage graph of the level (door midpoints, with a
waypoint 0.5 m before and after each door) and drives there through ``cmd_vel`` with a turn-then-go controller.
No occupancy grid, no obstacles: a test helper, not a navigator.

Params: ~map_file, ~level ('1'), ~osmag_frame (osmag), ~base_frame (base_link), ~max_v (0.8), ~max_w (1.5),
~xy_tolerance (0.1), ~yaw_tolerance (0.15).
"""
import heapq
import math

import actionlib
import rospy
import tf2_ros
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseFeedback, MoveBaseResult

from osmag_llm.map import load_map
from osmag_llm.map.geometry import point_in_polygon
from osmag_llm.sim.walls import distance_to_walls, level_walls


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class Router(object):

    def __init__(self, osm_map, level, clearance=0.3):
        self.m = osm_map
        self.level = level
        self.walls = level_walls(osm_map, level)
        self.clearance = clearance
        self._via = {}
        self.areas = [a for a in osm_map.areas_on_level(level) if not a.is_structure]
        self.edges = {}
        for p in osm_map.passages_on_level(level):
            if p.from_area and p.to_area and p.from_area != p.to_area:
                self.edges.setdefault(p.from_area, []).append((p, p.to_area))
                self.edges.setdefault(p.to_area, []).append((p, p.from_area))

    def area_at(self, x, y):
        a = self.m.area_at((x, y), self.level)
        return a.id if a is not None else None

    def door_points(self, p, from_area):
        (ax, ay), (bx, by) = p.a, p.b
        mx, my = (ax + bx) / 2.0, (ay + by) / 2.0
        nx, ny = -(by - ay), bx - ax
        n = math.hypot(nx, ny) or 1.0
        nx, ny = nx / n * 0.5, ny / n * 0.5
        before, after = (mx - nx, my - ny), (mx + nx, my + ny)
        area = self.m.areas[from_area]
        if not area.contains(before):
            before, after = after, before
        return [before, (mx, my), after]

    def clear(self, a, b):
        n = max(2, int(math.hypot(b[0] - a[0], b[1] - a[1]) / 0.1))
        for k in range(1, n):
            p = (a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n)
            if distance_to_walls(self.walls, p) < self.clearance:
                return False
        return True

    def via_points(self, area_id):
        if area_id not in self._via:
            poly = self.m.areas[area_id].polygon
            xs, ys = [p[0] for p in poly], [p[1] for p in poly]
            pts = []
            x = min(xs) + 0.25
            while x < max(xs):
                y = min(ys) + 0.25
                while y < max(ys):
                    if point_in_polygon((x, y), poly) and distance_to_walls(self.walls, (x, y)) >= 0.45:
                        pts.append((x, y))
                    y += 0.5
                x += 0.5
            self._via[area_id] = pts
        return self._via[area_id]

    def leg(self, a, b, area_id):
        """Waypoints from a to b inside one area: straight when clear, else through the best via point."""
        if area_id is None or self.clear(a, b):
            return [b]
        best = None
        for v in self.via_points(area_id):
            d = math.hypot(v[0] - a[0], v[1] - a[1]) + math.hypot(b[0] - v[0], b[1] - v[1])
            if (best is None or d < best[0]) and self.clear(a, v) and self.clear(v, b):
                best = (d, v)
        return [best[1], b] if best is not None else [b]

    def route(self, start, goal):
        coarse = self._coarse(start, goal)
        out, pos = [], start
        for p in coarse:
            area = self.area_at(pos[0], pos[1])
            out.extend(self.leg(pos, p, area))
            pos = p
        return out

    def _coarse(self, start, goal):
        a0, a1 = self.area_at(*start), self.area_at(*goal)
        if a0 is None or a1 is None:
            raise ValueError('start %s or goal %s is outside every area of level %s' % (start, goal, self.level))
        dist = {(a0, start): 0.0}
        heap = [(0.0, a0, start, [])]
        seen = set()
        while heap:
            d, area, pos, path = heapq.heappop(heap)
            if area == a1:
                return path + [goal]
            key = (area, pos)
            if key in seen:
                continue
            seen.add(key)
            for p, nxt in self.edges.get(area, []):
                pts = self.door_points(p, area)
                nd = d + math.hypot(pts[1][0] - pos[0], pts[1][1] - pos[1])
                if nd < dist.get((nxt, pts[2]), float('inf')):
                    dist[(nxt, pts[2])] = nd
                    heapq.heappush(heap, (nd, nxt, pts[2], path + pts))
        raise ValueError('no route from %s to %s' % (self.m.areas[a0].name, self.m.areas[a1].name))


class WaypointMoveBase(object):

    def __init__(self):
        self.router = Router(load_map(rospy.get_param('~map_file')), str(rospy.get_param('~level', '1')))
        self.frame = rospy.get_param('~osmag_frame', 'osmag')
        self.base = rospy.get_param('~base_frame', 'base_link')
        self.max_v = float(rospy.get_param('~max_v', 0.8))
        self.max_w = float(rospy.get_param('~max_w', 1.5))
        self.xy_tol = float(rospy.get_param('~xy_tolerance', 0.1))
        self.yaw_tol = float(rospy.get_param('~yaw_tolerance', 0.15))
        self.buf = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.buf)
        self.pub = rospy.Publisher('cmd_vel', Twist, queue_size=1)
        self.server = actionlib.SimpleActionServer('move_base', MoveBaseAction, self.execute, auto_start=False)
        self.server.start()

    def pose(self, frame=None):
        tf = self.buf.lookup_transform(frame or self.frame, self.base, rospy.Time(0), rospy.Duration(1.0))
        return tf.transform.translation.x, tf.transform.translation.y, yaw_of(tf.transform.rotation)

    def goal_in_osmag(self, ps):
        tf = self.buf.lookup_transform(self.frame, ps.header.frame_id or self.frame, rospy.Time(0),
                                       rospy.Duration(1.0))
        y0 = yaw_of(tf.transform.rotation)
        c, s = math.cos(y0), math.sin(y0)
        x, y = ps.pose.position.x, ps.pose.position.y
        return (c * x - s * y + tf.transform.translation.x, s * x + c * y + tf.transform.translation.y,
                wrap(yaw_of(ps.pose.orientation) + y0))

    def execute(self, goal):
        try:
            gx, gy, gyaw = self.goal_in_osmag(goal.target_pose)
            x, y, _ = self.pose()
            waypoints = self.router.route((x, y), (gx, gy))
        except (ValueError, tf2_ros.TransformException) as exc:
            self.server.set_aborted(MoveBaseResult(), str(exc))
            return
        rate = rospy.Rate(20)
        i = 0
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                self.pub.publish(Twist())
                self.server.set_preempted(MoveBaseResult(), 'preempted')
                return
            x, y, yaw = self.pose()
            cmd = Twist()
            if i < len(waypoints):
                wx, wy = waypoints[i]
                d = math.hypot(wx - x, wy - y)
                last = i == len(waypoints) - 1
                if d < (self.xy_tol if last else 0.25):
                    i += 1
                    continue
                err = wrap(math.atan2(wy - y, wx - x) - yaw)
                cmd.angular.z = max(-self.max_w, min(self.max_w, 2.5 * err))
                if abs(err) < 0.35:
                    cmd.linear.x = min(self.max_v, 1.2 * d + 0.1) * (1.0 - abs(err) / 0.35)
            else:
                err = wrap(gyaw - yaw)
                if abs(err) < self.yaw_tol:
                    self.pub.publish(Twist())
                    self.server.set_succeeded(MoveBaseResult(), 'arrived')
                    return
                cmd.angular.z = max(-self.max_w, min(self.max_w, 2.5 * err))
            self.pub.publish(cmd)
            fb = MoveBaseFeedback()
            fb.base_position.header.frame_id = self.frame
            fb.base_position.pose.position.x, fb.base_position.pose.position.y = x, y
            self.server.publish_feedback(fb)
            rate.sleep()


if __name__ == '__main__':
    rospy.init_node('move_base')
    WaypointMoveBase()
    rospy.spin()
