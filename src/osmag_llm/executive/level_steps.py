"""The executive's level changes (ROS-free): :class:`LevelChanger` takes the robot to another level through a level
connector with the ``ChangeLevel`` action (action/ChangeLevel.action: the simulator's ride, or on the robot
``level_change_operator``).  The ROS side (``ros_level_steps``) gives it an actionlib client; tests give fakes.

``change(nav, to_level, timeout_s, should_stop)``:

    connector: an area allowed to change level (``~level_change_areas``, elevators only by default) on both levels,
               the nearest by planned path length (``osmag/path_lengths``; straight lines when it does not answer)
    -> drive into it with the navigator's own ``navigate`` (move_base / osmag_navigator: a normal goal)
    -> ChangeLevel goal (connector id, from, to); ``should_stop`` cancels it (Preempted)
    -> SUCCESS: wait (bounded) until the robot's level (osmag/current_level) is the target
       TIMEOUT / CANCELLED / BAD_GOAL / FAILED / PREEMPTED: NavResult(False, one line naming the outcome)
"""
import logging
import math
import time
from typing import Callable, List, Optional, Sequence, Tuple

from osmag_llm.level_change.connectors import (DEFAULT_LEVEL_CHANGE_AREAS, OUTCOME_NAMES, SUCCESS, arrival_point,
                                               connector_areas)
from osmag_llm.map.levels import on_level, same_level

from . import types as t
from .interfaces import EuclideanPathLengths, PathLengths, StopFn, lengths_or_straight

log = logging.getLogger('osmag_llm.executive')
NO_RESULT = -1      # the action ended without a result (rejected, lost): the message has its state


class ChangeLevelClient(object):
    """The ``ChangeLevel`` action as :class:`LevelChanger` uses it (``name``: the action's resolved name)."""
    name = 'change_level'

    def wait_server(self, timeout_s: float) -> bool:
        """True when the action server is there (waits at most ``timeout_s``)."""
        raise NotImplementedError

    def send(self, connector_area_id: str, from_level: str, to_level: str, timeout_s: float) -> None:
        raise NotImplementedError

    def result(self) -> Optional[Tuple[int, str, str]]:
        """None while the goal runs, else (outcome, message, level the robot is on); outcome ``NO_RESULT`` when
        the action ended without a result."""
        raise NotImplementedError

    def cancel(self) -> None:
        """Cancel the running goal (returns once the server took it, or after a short wait)."""
        raise NotImplementedError


class _Fail(Exception):
    """The change cannot be done: the message is the NavResult's."""


class LevelChanger(object):
    """Level changes for :class:`~.ros_steps.RosNavigator` (``change_level``).

    ``current_level()``: the robot's level (osmag/current_level); ``path_lengths``: the planner's lengths for the
    connector choice (None: straight lines); ``level_wait_s``: how long a SUCCESS waits for ``current_level`` to
    report the target; ``on_level(level)``: called with the result's level on SUCCESS (a node told its level by a
    parameter follows it there)."""

    def __init__(self, client: ChangeLevelClient, osm_map, usages: Sequence[str] = DEFAULT_LEVEL_CHANGE_AREAS,
                 current_level: Callable[[], str] = lambda: '', path_lengths: Optional[PathLengths] = None,
                 level_wait_s: float = 10.0, server_wait_s: float = 0.2, recheck_s: float = 10.0,
                 frame_id: str = 'osmag', clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], None] = time.sleep, poll_s: float = 0.05,
                 on_level: Optional[Callable[[str], None]] = None):
        if not level_wait_s > 0:
            raise ValueError('level_switch_timeout_s must be > 0, not %r' % (level_wait_s,))
        self.client, self.map, self.usages = client, osm_map, tuple(usages)
        self.connectors = connector_areas(osm_map, self.usages) if osm_map is not None else []
        self.current_level, self.path_lengths = current_level, path_lengths
        self.level_wait_s, self.server_wait_s, self.recheck_s = float(level_wait_s), server_wait_s, recheck_s
        self.frame_id, self.clock, self.sleep, self.poll_s, self.on_level = frame_id, clock, sleep, poll_s, on_level
        self._server = None     # (checked at, reachable)

    # ------------------------------------------------------------------ availability
    def _server_missing(self, fresh: bool = False) -> str:
        now = self.clock()
        if fresh or self._server is None or now - self._server[0] >= self.recheck_s:
            self._server = (now, bool(self.client.wait_server(self.server_wait_s)))
        return '' if self._server[1] else 'no %s action server (waited %.1f s)' % (self.client.name,
                                                                                  self.server_wait_s)

    def unavailable(self) -> str:
        """'' when level changes can be tried, else why not (no connector, no server)."""
        if self.map is None:
            return 'no ~osmag_file: the level connectors are unknown'
        if not self.connectors:
            return 'no level connector in the map (level_change_areas: %s)' % ', '.join(self.usages)
        return self._server_missing()

    def available(self) -> bool:
        """The action server is reachable (a short wait, remembered ``recheck_s``) and the map has a connector."""
        return not self.unavailable()

    # ------------------------------------------------------------------ the connector
    def between(self, from_level: str, to_level: str) -> List:
        return [a for a in self.connectors if on_level(a.levels, from_level) and on_level(a.levels, to_level)]

    def choose(self, start: Optional[t.Pose2D], from_level: str, to_level: str, timeout_s: float = 5.0):
        """(area, pose inside it, length) of the nearest connector between the levels; raises ``_Fail``."""
        cands = self.between(from_level, to_level)
        if not cands:
            raise _Fail('no level connector (%s) between level %s and level %s'
                        % (', '.join(self.usages), from_level, to_level))
        points = [arrival_point(a) for a in cands]
        poses = [t.Pose2D(x, y, math.atan2(y - start.y, x - start.x) if start is not None else 0.0, self.frame_id,
                          'connector', a.label()) for a, (x, y) in zip(cands, points)]
        if start is None:
            return cands[0], poses[0], 0.0
        lengths = lengths_or_straight(self.path_lengths, EuclideanPathLengths(), start, poses, timeout_s=timeout_s,
                                      what='the level connectors')
        ok = [(d, i) for i, d in enumerate(lengths) if d >= 0]
        if not ok:
            raise _Fail('no planned path to a level connector (%s)' % ', '.join(a.label() for a in cands))
        d, i = min(ok)
        return cands[i], poses[i], d

    # ------------------------------------------------------------------ the change
    def change(self, nav, to_level: str, timeout_s: float, should_stop: StopFn) -> t.NavResult:
        """Drive into the connector, ride it, wait for the level; raises Preempted when ``should_stop``."""
        end = self.clock() + float(timeout_s)
        here = self.current_level() or ''
        if not here:
            return t.NavResult(False, 'the robot\'s level is unknown (osmag/current_level): no level change')
        if same_level(here, to_level):
            return t.NavResult(True, 'already on level %s' % to_level)
        why = self.unavailable() or self._server_missing(fresh=True)
        if why:
            return t.NavResult(False, why)
        try:
            area, pose, d = self.choose(nav.robot_pose(), here, to_level, min(5.0, max(0.1, end - self.clock())))
        except _Fail as exc:
            return t.NavResult(False, str(exc))
        log.info('executive: level %s -> %s through %s (%.1f m away)', here, to_level, area.label(), d)
        drive = nav.navigate(pose, max(0.1, end - self.clock()), should_stop)
        if should_stop():
            raise t.Preempted('while driving into %s' % area.label())
        if not drive.ok:
            return t.NavResult(False, 'could not drive into %s: %s' % (area.label(), drive.message or 'failed'))
        left = max(1.0, end - self.clock())
        self.client.send(area.id, here, to_level, left)
        ride_end = self.clock() + left + 5.0       # the server's own timeout first, then ours
        while True:
            r = self.client.result()
            if r is not None:
                break
            if should_stop():
                self.client.cancel()
                raise t.Preempted('while riding %s to level %s' % (area.label(), to_level))
            if self.clock() >= ride_end:
                self.client.cancel()
                return t.NavResult(False, '%s TIMEOUT: no result within %.0f s (goal cancelled)'
                                   % (self.client.name, left + 5.0))
            self.sleep(self.poll_s)
        outcome, message, level = r
        if outcome != SUCCESS:
            name = OUTCOME_NAMES.get(outcome, 'no result' if outcome == NO_RESULT else 'outcome %d' % outcome)
            return t.NavResult(False, '%s %s: %s' % (self.client.name, name, message or '-'))
        if self.on_level is not None:
            self.on_level(level or to_level)
        wait_end = self.clock() + self.level_wait_s
        while not same_level(self.current_level() or '', to_level):
            if should_stop():
                raise t.Preempted('while waiting for level %s' % to_level)
            if self.clock() >= wait_end:
                return t.NavResult(False, '%s SUCCESS, but the robot\'s level is still %r after %.0f s '
                                          '(osmag/current_level)' % (self.client.name, self.current_level() or '',
                                                                     self.level_wait_s))
            self.sleep(self.poll_s)
        return t.NavResult(True, 'rode %s from level %s to level %s%s' % (area.label(), here, to_level,
                                                                         ': %s' % message if message else ''))
