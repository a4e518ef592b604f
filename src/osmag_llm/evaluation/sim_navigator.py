"""The simulated navigator of ``eval_sim_search`` (ROS-free): the robot "drives" the batch planner's path.

``navigate(pose)`` asks the planner for the path from the robot to the pose on the robot's level; no path ->
``NavResult(False, 'no path ...')``.  While the detector watches (the executive's WATCH mode), the robot checks the
forward view every ``step_m`` of path (0.5 m: once per second at 0.5 m/s) and stops where the executive's
``should_stop`` turns true (a hit); the odometer then grows by the part of the path driven.  Otherwise the robot
arrives at the pose (odometer + the planned length) facing the pose's yaw.  No level changes.
"""
import math
from typing import List, Tuple

from .sim_detector import CHECK_PERIOD_S, SPEED_M_S, PinnedDetector, SimRobot

Point = Tuple[float, float]


def walk(points: List[Point], step_m: float):
    """(x, y, heading, distance along the polyline) every ``step_m`` along ``points`` (not the start)."""
    out = []
    done, next_at = 0.0, step_m
    for (ax, ay), (bx, by) in zip(points, points[1:]):
        seg = math.hypot(bx - ax, by - ay)
        if seg <= 0.0:
            continue
        heading = math.atan2(by - ay, bx - ax)
        while next_at <= done + seg:
            f = (next_at - done) / seg
            out.append((ax + f * (bx - ax), ay + f * (by - ay), heading, next_at))
            next_at += step_m
        done += seg
    return out, done


class PlannedNavigator(object):
    """Implements the executive's ``Navigator`` (navigate, robot_pose; no level change)."""

    def __init__(self, robot: SimRobot, planner, detector: PinnedDetector,
                 step_m: float = SPEED_M_S * CHECK_PERIOD_S):
        self.robot, self.planner, self.detector, self.step_m = robot, planner, detector, float(step_m)
        self.legs = 0
        self.trace = []   # type: List[Point]   # the path driven, every leg's points (eval_sim_search --png)

    def navigate(self, pose, timeout_s, should_stop):
        from ..executive import types as t
        r = self.robot
        length, pts = self.planner.path(r.level, (r.x, r.y), (pose.x, pose.y))
        if length is None:
            return t.NavResult(False, 'no path from (%.2f, %.2f) to (%.2f, %.2f) on level %s'
                               % (r.x, r.y, pose.x, pose.y, r.level))
        self.legs += 1
        if self.detector.watching and len(pts) > 1:
            steps, total = walk(pts, self.step_m)
            for x, y, heading, along in steps:
                self.detector.check_forward(x, y, heading)
                if should_stop():
                    self.trace.extend((sx, sy) for sx, sy, _, d in steps if d <= along)
                    r.odo += length * (along / total if total > 0 else 1.0)
                    r.x, r.y, r.yaw = x, y, heading
                    return t.NavResult(False, 'stopped on the way')
        self.trace.extend(pts)
        r.odo += length
        r.x, r.y, r.yaw = pose.x, pose.y, pose.yaw
        return t.NavResult(True)

    def robot_pose(self):
        from ..executive import types as t
        return t.Pose2D(self.robot.x, self.robot.y, self.robot.yaw)

    def can_change_level(self) -> bool:
        return False

    def change_level(self, to_level, timeout_s, should_stop):
        from ..executive import types as t
        return t.NavResult(False, 'the simulated navigator does not change levels')


class PlannerPathLengths(object):
    """The executive's ``PathLengths`` on the batch planner (goals on another level: unreachable, -1)."""

    def __init__(self, planner, robot: SimRobot):
        self.planner, self.robot = planner, robot
        self.calls = 0

    def lengths(self, start, goals, start_level='', goal_levels=None, timeout_s=5.0):
        self.calls += 1
        level = start_level or self.robot.level
        same = [i for i, _ in enumerate(goals)
                if not goal_levels or i >= len(goal_levels) or not goal_levels[i] or goal_levels[i] == level]
        out = [-1.0] * len(goals)
        got = self.planner.lengths(level, (start.x, start.y), [(goals[i].x, goals[i].y) for i in same])
        for i, d in zip(same, got):
            out[i] = -1.0 if d is None else d
        return out
