"""The search executive's state machine (ROS-free): query -> rounds of retrieval -> for each room (expected-cost
order) and each of its nodes: approach pose -> navigate (watching on the way) -> detect -> stop at the first found,
or when the budget is spent.

    [system ready?] ─▶ round r: RETRIEVING (with what was searched) ─▶ approach poses of the new nodes
      ─▶ next room by likelihood / travel cost ─▶ for its nodes: [other level?] [searched from here?]
         ─▶ NAVIGATING (WATCH on the way: a hit stops the robot, a detection there confirms) ─▶ DETECTING
      ─▶ round r+1 ... ─▶ a last round: the sweep of the remaining rooms by room-type probability
    end: SUCCESS | BUDGET_EXHAUSTED | NOT_FOUND / NAVIGATION_FAILED / DETECTION_FAILED / OTHER_LEVEL
         | SYSTEM_UNAVAILABLE (a step raised SystemUnavailable) | PREEMPTED | TIMEOUT | BAD_GOAL | BAD_QUERY

Preemption and the overall time limit are checked before every step and polled by the steps themselves
(``should_stop``); each step has its own timeout.  Nothing raises out of :meth:`SearchExecutive.run`.
"""
import logging
import math
import time
from typing import Callable, List, Optional

from osmag_llm.pose import angle_diff

from . import types as t
from .config import ExecutiveConfig, _as_bool  # noqa: F401 - ExecutiveConfig is imported from here by its users
from .goal import goal_problem, object_of_query  # noqa: F401 - object_of_query is imported from here too
from .interfaces import (Approacher, Detector, EuclideanPathLengths, LookHint, Navigator, ObservationSink, PathLengths,
                         RetrieveRequest, Retriever, SystemCheck)
from .local import drop_transit
from .ordering import CostOrder, group_rooms
from .search_state import SearchState, Stop, last_message, map_exhausted, map_node_missed
from .twins import with_twins

log = logging.getLogger('osmag_llm.executive')
MOVED_SWEEP_FACTOR = 3             # a moved object's sweep: this many times the budget's rooms compete (cost order)
OTHER_LEVEL_POSE = 'other level'   # Pose2D.source of a node's position, before the robot is on its level


def look_hint(node: t.ResponseNode, pose: t.Pose2D, cfg: ExecutiveConfig) -> LookHint:
    """Where to look first at a node: the object itself; for a viewpoint, a point ahead of the pose; a room: none."""
    if node.kind == 'object' and cfg.object_look_hint:
        z = node.z if node.z and node.z > 0 else cfg.hint_height_m
        return (node.frame_id, (node.x, node.y, z))
    if node.kind == 'viewpoint':
        d = cfg.viewpoint_hint_distance_m
        return (pose.frame_id, (pose.x + d * math.cos(pose.yaw), pose.y + d * math.sin(pose.yaw), cfg.hint_height_m))
    return None


class SearchExecutive(object):

    def __init__(self, retriever: Retriever, approacher: Approacher, navigator: Navigator, detector: Detector,
                 config: Optional[ExecutiveConfig] = None, odometer: Optional[Callable[[], float]] = None,
                 current_level: Optional[Callable[[], str]] = None, clock: Callable[[], float] = time.monotonic,
                 on_progress: Optional[Callable[[str, int, t.SearchResult], None]] = None,
                 path_lengths: Optional[PathLengths] = None, observations: Optional[ObservationSink] = None,
                 system_check: Optional[SystemCheck] = None, sleep: Callable[[float], None] = time.sleep):
        self.retriever = retriever
        self.sleep = sleep
        self.approacher = approacher
        self.navigator = navigator
        self.detector = detector
        self.cfg = config or ExecutiveConfig()
        self.odometer = odometer or (lambda: 0.0)
        self.current_level = current_level or (lambda: '')
        self.clock = clock
        self.on_progress = on_progress
        self.path_lengths = path_lengths or EuclideanPathLengths(self.cfg.level_change_cost_m)
        self.observations = observations
        self.system_check = system_check
        self.order = None       # the CostOrder of the last run (its ``calls`` count path-length requests)
        self._twins_error = ''

    # ------------------------------------------------------------------ helpers
    def _progress(self, state, index, result):
        if self.on_progress is not None:
            try:
                self.on_progress(state, index, result)
            except Exception:  # noqa: BLE001 - a broken feedback publisher must not end the search
                log.exception('executive: progress callback failed')

    def _odo(self):
        try:
            return float(self.odometer())
        except Exception:  # noqa: BLE001
            return 0.0

    def run(self, query: str, mode: str = '', object_name: str = '', should_stop: Optional[Callable[[], bool]] = None,
            budget_rooms=0, budget_distance_m=0.0, timeout_s=0.0) -> t.SearchResult:
        """One search.  ``budget_rooms`` / ``budget_distance_m`` / ``timeout_s``: 0 = the config's; negative, NaN
        or inf -> BAD_GOAL."""
        start = self.clock()
        res = t.SearchResult()
        bad = goal_problem(budget_rooms, budget_distance_m, timeout_s, object_name)
        if bad:
            res.outcome, res.message = t.BAD_GOAL, 'bad goal: %s' % bad
            self._progress(t.DONE, -1, res)
            return res
        total = float(timeout_s) or self.cfg.total_timeout_s
        rooms = int(budget_rooms) or self.cfg.budget_rooms
        dist = float(budget_distance_m) or self.cfg.budget_distance_m
        deadline = start + total if total > 0 else float('inf')
        stop = Stop(self.clock, deadline, should_stop or (lambda: False), self._odo, dist)
        self._total = total
        self._total_name = "the goal's timeout_s" if float(timeout_s) else 'total_timeout_s'
        try:
            self._run(query, mode, object_name, res, stop, rooms)
        except t.Preempted as exc:
            self._interrupted(res, stop, str(exc))
        except t.SystemUnavailable as exc:
            res.outcome, res.found = t.SYSTEM_UNAVAILABLE, False
            res.message = 'system unavailable: %s' % exc
            for r in res.rounds[-1:]:
                if not r.ended:
                    r.ended, r.message = t.ROUND_SYSTEM, str(exc)
        except Exception as exc:  # noqa: BLE001 - the action must answer, whatever happened
            log.exception('executive: search for %r failed', query)
            res.outcome, res.found = t.INTERNAL_ERROR, False
            res.message = 'internal error: %s: %s' % (type(exc).__name__, exc)
        self._commit_observations(res)
        res.elapsed_s = self.clock() - start
        res.path_length_m = stop.driven()
        self._progress(t.DONE, -1, res)
        return res

    def _commit_observations(self, res):
        if self.observations is None or not self.cfg.record_observations:
            return
        try:
            err = self.observations.commit()
        except Exception as exc:  # noqa: BLE001 - a write failure never costs the result
            err = '%s: %s' % (type(exc).__name__, exc)
        if err:
            res.observation_message = err
            res.message += '; observations not written: %s' % err
            log.warning('executive: observations not written: %s', err)

    def _interrupted(self, res, stop, message):
        for r in res.rounds[-1:]:
            if not r.ended:
                r.ended = t.ROUND_INTERRUPTED
        if stop.requested():
            res.outcome, res.message = t.PREEMPTED, 'preempted' + (': %s' % message if message else '')
        elif stop.expired():
            res.outcome = t.TIMEOUT
            res.message = 'the search took longer than %s %.3g s%s' % (
                self._total_name, self._total, ' (%s)' % message if message else '')
        else:
            res.outcome, res.message = t.PREEMPTED, message or 'preempted'
        res.found = False

    @staticmethod
    def _check(stop, step):
        if stop():
            raise t.Preempted('before %s' % step)

    # ------------------------------------------------------------------ the rounds
    def _run(self, query, mode, object_name, res, stop, budget_rooms):
        cfg = self.cfg
        if not query or not query.strip():
            res.outcome, res.message = t.BAD_QUERY, 'empty query'
            return
        if self.system_check is not None:
            self._check(stop, 'the system check')
            missing = self.system_check.wait_ready(stop.remaining(cfg.system_wait_s), stop)
            if stop():
                raise t.Preempted('while waiting for the system')
            if missing:
                raise t.SystemUnavailable(missing)
        self.order = CostOrder(self.path_lengths, cfg.order, cfg.room_search_cost_m, cfg.level_change_cost_m,
                               min(5.0, cfg.retrieve_timeout_s))
        st = SearchState(budget_rooms)
        for rnd in range(1, max(1, cfg.max_rounds) + 1):
            self._progress(t.RETRIEVING, -1, res)
            self._check(stop, 'retrieval round %d' % rnd)
            req = RetrieveRequest(query, mode, stop.remaining(cfg.retrieve_timeout_s), self.current_level() or '',
                                  sorted(st.tried | st.other_level_rooms), list(st.rooms_searched),
                                  max_rooms=cfg.later_round_rooms if rnd > 1 else 0, round=rnd)
            try:
                answer = self.retriever.retrieve_round(req, stop)
            except t.Preempted:
                raise
            except t.RetrievalError as exc:
                if stop():
                    raise t.Preempted('during retrieval')
                if rnd == 1:
                    res.outcome = t.BAD_QUERY if getattr(exc, 'bad_query', False) else t.RETRIEVAL_FAILED
                    res.message = 'retrieval failed: %s' % exc
                    return
                res.rounds.append(t.Round(rnd, ended=t.ROUND_EMPTY, message='retrieval failed: %s' % exc))
                break
            if rnd == 1:
                res.answer = answer
            new = [n for n in answer.nodes if n.node_id not in st.tried]
            if cfg.max_nodes > 0:
                new = new[:max(0, cfg.max_nodes - len(res.visits))]
            if rnd == 1 and not new:
                res.outcome = t.RETRIEVAL_FAILED
                res.message = 'retrieval answered no node%s' % (': %s' % answer.message if answer.message else '')
                return
            if rnd == 1:
                res.object_name = object_name.strip() or object_of_query(query, [n.room_name for n in new])
            rd = t.Round(rnd, 'retrieval')
            res.rounds.append(rd)
            if not new:
                rd.ended = t.ROUND_EMPTY
                break
            new, room_p = self._with_twins(new, res.object_name, query, st)
            if self._search_round(rd, new, res, stop, st, room_p):
                return
            if cfg.max_nodes > 0 and len(res.visits) >= cfg.max_nodes or cfg.sweep and cfg.sweep_moved_early and \
                    map_exhausted(self.retriever.map, res.visits, res.object_name):
                break                   # (a moved object, every map node of it searched: on to the sweep)
        if cfg.sweep and not (cfg.max_nodes > 0 and len(res.visits) >= cfg.max_nodes) and \
                not st.budget_spent(self.cfg):
            cut = False
            self._check(stop, 'the sweep')
            swept = self.retriever.sweep_rooms(query, res.object_name, self.current_level() or '',
                                               list(st.rooms_searched), stop.remaining(cfg.retrieve_timeout_s))
            swept = [(n, p) for n, p in swept if n.node_id not in st.tried and n.room_id not in st.rooms_searched]
            # corridors are driven through, watched: swept only with ~sweep_corridors or without the watch
            swept = drop_transit(swept, self.retriever.transit_rooms(), cfg.sweep_corridors or not cfg.on_the_way)
            # the most probable rooms the budget can still visit, then in cost order; a moved object (the map's own
            # node of it searched, not there) may be anywhere: MOVED_SWEEP_FACTOR times as many rooms compete on
            # probability against travel (the cost order), so near rooms of any type come early
            if st.budget_rooms > 0:
                left = max(0, st.budget_rooms - len(st.rooms_started))
                moved = cfg.sweep_moved_by_cost and map_node_missed(res.visits, res.object_name)
                keep = left * (MOVED_SWEEP_FACTOR if moved else 1)
                cut = len(swept) > keep
                swept = swept[:keep]
            swept = [(v, p) for n, p in swept       # each room's stops, that cover it (coverage.py)
                     for v in self.retriever.room_views(n, cfg.sweep_view_radius_m, cfg.sweep_points_per_room)]
            if cfg.max_nodes > 0:
                swept = swept[:max(0, cfg.max_nodes - len(res.visits))]
            if swept:
                rd = t.Round(len(res.rounds) + 1, 'sweep')
                res.rounds.append(rd)
                if self._search_round(rd, [n for n, _ in swept], res, stop, st,
                                      dict((n.room_id, p) for n, p in swept)):
                    return
            if cut and res.rounds:      # rooms were left that the budget could not visit: it ended the search
                self._budget_end(res, st, res.rounds[-1], stop)
                return
        self._conclude(res, st)

    def _with_twins(self, nodes, object_name, query, st):
        """The round's nodes and the other instances of its object (twins.py), each as likely as the answer
        room it stands for (room likelihoods: ``rank_decay`` by the answer's order), or (nodes, None)."""
        if self.cfg.twin_rooms <= 0 or self._twins_error:
            return nodes, None
        pose = self._robot_pose(st)
        try:
            found = self.retriever.twins(nodes, object_name, query, (pose.x, pose.y) if pose is not None else None,
                                         self.cfg.twin_rooms, list(st.rooms_searched) + sorted(st.other_level_rooms))
        except Exception as exc:  # noqa: BLE001 - no room typing: no twins, said once
            self._twins_error = '%s: %s' % (type(exc).__name__, exc)
            log.warning('executive: no twins (room types unavailable: %s)', self._twins_error)
            return nodes, None
        found = [(n, src) for n, src in found if n.node_id not in st.tried]
        if found:
            log.info('executive: %d other room(s) with %r: %s', len(found), object_name,
                     ', '.join(n.room_name for n, _ in found))
        return with_twins(nodes, found, self.cfg.rank_decay)

    def _search_round(self, rd, nodes, res, stop, st, room_p):
        """Search the nodes of one round; True when the search ends (found or budget spent)."""
        cfg = self.cfg
        level = self.current_level()
        first = len(res.visits)
        visits = [t.Visit(n, round=rd.index) for n in nodes]
        res.visits.extend(visits)
        for n in nodes:
            st.tried.add(n.node_id)
            if n.room_id not in rd.room_ids:
                rd.room_ids.append(n.room_id)
                rd.room_names.append(n.room_name)
            rd.node_ids.append(n.node_id)
        log.info('executive: round %d (%s): %r at %d node(s) (%s)', rd.index, rd.source, res.object_name,
                 len(nodes), ', '.join('%s/%s' % (n.room_name, n.node_id) for n in nodes))
        # levels, then approach poses of this round's nodes
        todo = []
        for i, v in enumerate(visits):
            if not v.node.on_level(level) and cfg.skip_other_levels:
                v.status = t.SKIPPED_LEVEL
                v.message = 'on level %s, the robot is on level %s' % (v.node.level, level)
                st.other_level.append(v)
                st.other_level_rooms.add(v.node.room_id)    # never asked for again (rooms the robot cannot reach)
                continue
            if not v.node.on_level(level):
                # the approach services know this level's grid only: the node's own position orders it (straight
                # line + level_change_cost_m); its approach pose comes once the robot is on its level (_visit)
                v.pose = t.Pose2D(v.node.x, v.node.y, 0.0, v.node.frame_id, OTHER_LEVEL_POSE)
                todo.append(v)
                continue
            self._progress(t.APPROACHING, first + i, res)
            self._check(stop, 'the approach pose of %s' % v.node.node_id)
            if not self._approach(v, stop):
                continue
            todo.append(v)
        # this level's nodes first, then the other levels' (after a level change, the level the robot is on)
        here = [v for v in todo if v.node.on_level(level)]
        there = [v for v in todo if v not in here]
        for part in (here, there):
            groups = group_rooms(part, cfg.rank_decay, room_p)
            while groups:
                g, unreachable = self.order.next_room(groups, self._robot_pose(st), self.current_level())
                for c in g.items:
                    v = c.visit
                    if unreachable:
                        v.status, v.message = t.NAV_FAILED, 'no planned path (path lengths)'
                        continue
                    if st.budget_spent(cfg, v.node.room_id, stop):
                        self._budget_end(res, st, rd, stop)
                        return True
                    if self._visit_timed(res.visits.index(v), v, res, st, stop):
                        rd.ended = t.ROUND_FOUND
                        return True
                if g.room_id not in st.rooms_searched and any(
                        c.visit.status in (t.SEARCHED, t.FOUND) for c in g.items):
                    st.rooms_searched.append(g.room_id)
                if (groups or part is here and there) and self._moved_now(rd, res):
                    self._skip_moved(visits)
                    rd.ended = t.ROUND_MOVED
                    return False
        rd.ended = t.ROUND_EXHAUSTED
        return False

    def _moved_now(self, rd, res):
        """True in a retrieval round once every node of the map that is the object was searched without seeing it
        (``~sweep_moved_early``): it moved, and the round's other rooms (the retriever's guesses) give way to the
        sweep, which orders the rooms of the building by probability and travel from here."""
        return self.cfg.sweep and self.cfg.sweep_moved_early and rd.source == 'retrieval' and \
            map_exhausted(self.retriever.map, res.visits, res.object_name)

    @staticmethod
    def _skip_moved(visits):
        for v in visits:
            if v.status == t.PENDING:
                v.status, v.message = t.SKIPPED_MOVED, 'the object moved (every map node of it searched): the sweep'

    def _robot_pose(self, st):
        try:
            p = self.navigator.robot_pose()
        except Exception:  # noqa: BLE001
            p = None
        return p if p is not None else st.last_pose

    def _budget_end(self, res, st, rd, stop):
        rd.ended = t.ROUND_BUDGET
        for v in res.visits:
            if v.status == t.PENDING:
                v.status = t.SKIPPED_BUDGET
        res.found, res.outcome = False, t.BUDGET_EXHAUSTED
        if stop.over_distance():
            why = 'budget_distance_m %.1f m spent (%.1f m driven)' % (stop.budget_m, stop.driven())
        else:
            why = 'budget_rooms %d spent' % st.budget_rooms
        res.message = '%s not found: %s; %d room(s) visited, %d node(s) searched in %d round(s)' % (
            res.object_name, why, len(st.rooms_arrived), sum(1 for v in res.visits if v.status == t.SEARCHED),
            len(res.rounds))
        res.rooms_visited = len(st.rooms_arrived)

    def _visit_timed(self, i, visit, res, st, stop):
        t0, odo0 = self.clock(), self._odo()
        try:
            self._visit(i, visit, res, st, stop)
        except (t.Preempted, t.SystemUnavailable):
            visit.status = t.INTERRUPTED
            raise
        finally:
            visit.duration_s = self.clock() - t0
            visit.path_length_m = max(0.0, self._odo() - odo0)
            res.rooms_visited = len(st.rooms_arrived)
        log.info('executive: node %d/%d %s (%s, %s): %s%s', i + 1, len(res.visits), visit.node.node_id,
                 visit.node.room_name, visit.node.label[:40], visit.status,
                 ' - %s' % visit.message if visit.message else '')
        return visit.status == t.FOUND

    def _visit(self, i, visit, res, st, stop):
        cfg = self.cfg
        node, pose = visit.node, visit.pose
        if pose.source != OTHER_LEVEL_POSE and self._revisit(visit, st):
            return
        changed = False
        if not node.on_level(self.current_level()):
            if not self.navigator.can_change_level():
                visit.status = t.SKIPPED_LEVEL
                visit.message = 'on level %s, the robot is on level %s and cannot change level' % (
                    node.level, self.current_level())
                st.other_level.append(visit)
                return
            if not self._change_level(i, visit, res, stop):
                return
            changed = True
        if pose.source == OTHER_LEVEL_POSE:     # on the node's level now: its approach pose on this level's grid
            self._progress(t.APPROACHING, i, res)
            self._check(stop, 'the approach pose of %s' % node.node_id)
            # right after a ride the navigator's grid may lag the level: asked again for up to approach_timeout_s
            if not self._approach(visit, stop, cfg.approach_timeout_s if changed else 0.0) or \
                    self._revisit(visit, st):
                return
        pose = visit.pose
        # ---- navigate, watching on the way
        self._progress(t.NAVIGATING, i, res)
        self._check(stop, 'navigating to %s' % node.node_id)
        st.rooms_started.add(node.room_id)
        hit = self._navigate_watching(visit, res, st, stop)
        if hit is True:
            return
        nav = hit
        if not nav.ok:
            if stop.over_distance():
                visit.status, visit.message = t.INTERRUPTED, 'budget_distance_m spent while driving'
                return
            visit.status, visit.message = t.NAV_FAILED, nav.message or 'navigation failed'
            return
        st.last_pose = pose
        res.nodes_visited += 1
        st.rooms_arrived.add(node.room_id)
        # ---- detect
        self._progress(t.DETECTING, i, res)
        self._check(stop, 'detecting at %s' % node.node_id)
        det = self.detector.detect(res.object_name, look_hint(node, pose, cfg), stop.remaining(cfg.detection_timeout_s),
                                   stop)
        if stop() and not det.found:
            raise t.Preempted('while detecting at %s' % node.node_id)
        if det.found:
            self._found(i, visit, res, det, False)
            return
        if not det.ok:
            visit.status = t.DETECT_FAILED
            visit.message = '%s: %s' % (det.outcome_name or 'error', det.message)
            return
        visit.status, visit.message = t.SEARCHED, det.message
        st.searched.append((pose, self.current_level()))
        self._record_miss(node, res.object_name)

    def _revisit(self, visit, st):
        """True (SKIPPED_REVISIT) when a detection ran near the visit's pose already, on the node's level."""
        pose, cfg = visit.pose, self.cfg
        for p, lv in st.searched:      # (pose, level): the same x, y on another level is another place
            if p.frame_id == pose.frame_id and math.hypot(p.x - pose.x, p.y - pose.y) <= cfg.revisit_radius_m \
                    and abs(angle_diff(p.yaw, pose.yaw)) <= cfg.revisit_yaw_rad and visit.node.on_level(lv):
                visit.status = t.SKIPPED_REVISIT
                visit.message = 'searched from (%.2f, %.2f) already' % (p.x, p.y)
                return True
        return False

    def _approach(self, visit, stop, retry_s=0.0):
        """The visit's approach pose (True), or APPROACH_FAILED (False); a failure is asked again every 0.5 s for
        ``retry_s``."""
        end = self.clock() + retry_s
        while True:
            try:
                visit.pose = self.approacher.approach(visit.node, stop.remaining(self.cfg.approach_timeout_s))
                return True
            except t.StepError as exc:
                if self.clock() + 0.5 > end or stop():
                    visit.status, visit.message = t.APPROACH_FAILED, 'no approach pose: %s' % exc
                    return False
                log.info('executive: approach pose of %s: %s (asked again)', visit.node.node_id, exc)
            self.sleep(0.5)

    def _change_level(self, i, visit, res, stop):
        """Take the robot to the node's level (CHANGING_LEVEL); False when the change failed (the visit is
        NAV_FAILED, the message says why)."""
        to = visit.node.levels()[0]
        self._progress(t.CHANGING_LEVEL, i, res)
        self._check(stop, 'changing level to %s' % to)
        ch = self.navigator.change_level(to, stop.remaining(self.cfg.navigation_timeout_s), stop)
        if stop():
            raise t.Preempted('while changing level to %s' % to)
        if not ch.ok:
            visit.status, visit.message = t.NAV_FAILED, 'level change to %s failed: %s' % (to, ch.message)
            return False
        log.info('executive: on level %s: %s', to, ch.message)
        return True

    def _navigate_watching(self, visit, res, st, stop):
        """Drive to the visit's pose; True when a hit on the way was confirmed (the visit is FOUND), else the
        NavResult of the drive."""
        cfg = self.cfg
        pose = visit.pose
        watching = False
        if cfg.on_the_way:
            try:
                watching = bool(self.detector.watch_start(res.object_name, stop.remaining(cfg.navigation_timeout_s)))
            except (t.Preempted, t.SystemUnavailable):
                raise
            except Exception as exc:  # noqa: BLE001 - no watch: drive without it
                log.warning('executive: watch on the way failed to start: %s', exc)
        try:
            def nav_stop():
                return stop() or stop.over_distance() or (watching and self.detector.watch_hit() is not None)
            try:
                nav = self.navigator.navigate(pose, stop.remaining(cfg.navigation_timeout_s), nav_stop)
            except t.Preempted:
                if stop():
                    raise
                nav = t.NavResult(False, 'stopped on the way')     # a watch hit or the distance budget
            hit = self.detector.watch_hit() if watching else None
        finally:
            if watching:
                self.detector.watch_stop()
        if stop():
            raise t.Preempted('while navigating to %s' % visit.node.node_id)
        if hit is None or not hit.found:
            return nav
        # a hit on the way: the robot stopped; confirm with a normal detection from here
        log.info('executive: %s seen on the way to %s (%s): confirming', res.object_name, visit.node.node_id,
                 hit.message)
        hint = (hit.frame_id, tuple(hit.position)) if hit.position is not None and hit.frame_id else None
        self._progress(t.DETECTING, res.visits.index(visit), res)
        det = self.detector.detect(res.object_name, hint, stop.remaining(cfg.detection_timeout_s), stop)
        if stop() and not det.found:
            raise t.Preempted('while confirming a hit on the way')
        if det.found:
            res.nodes_visited += 1
            self._found(res.visits.index(visit), visit, res, det, True)
            return True
        log.info('executive: the hit on the way was not confirmed (%s): driving on', det.message)
        try:
            nav = self.navigator.navigate(pose, stop.remaining(cfg.navigation_timeout_s),
                                          lambda: stop() or stop.over_distance())
        except t.Preempted:
            if stop():
                raise
            nav = t.NavResult(False, 'stopped on the way')
        if stop():
            raise t.Preempted('while navigating to %s' % visit.node.node_id)
        return nav

    def _found(self, i, visit, res, det, on_the_way):
        node = visit.node
        visit.status, visit.message, visit.on_the_way = t.FOUND, det.message, on_the_way
        res.found, res.outcome, res.node, res.detection = True, t.SUCCESS, node, det
        res.found_on_the_way = on_the_way
        where = ('at (%.2f, %.2f, %.2f) in %s' % (tuple(det.position) + (det.frame_id,))
                 if det.position is not None else 'without a 3D position')
        res.message = 'found %s %s, %s response node #%d %s (%s, %s), round %d' % (
            res.object_name, where, 'on the way to' if on_the_way else 'from', i + 1, node.node_id, node.kind,
            node.room_name, visit.round)
        if self.observations is not None and self.cfg.record_observations and det.position is not None:
            try:
                self.observations.seen(node, res.object_name, tuple(det.position), self.current_level() or '',
                                       float(det.confidence), det.frame_id or '')
            except Exception as exc:  # noqa: BLE001
                log.warning('executive: observation of %s not recorded: %s', res.object_name, exc)

    def _record_miss(self, node, object_name):
        if self.observations is not None and self.cfg.record_observations:
            try:
                self.observations.missed(node, object_name)
            except Exception as exc:  # noqa: BLE001
                log.warning('executive: miss at %s not recorded: %s', node.node_id, exc)

    # ------------------------------------------------------------------ the end
    def _conclude(self, res, st):
        statuses = [v.status for v in res.visits]
        res.found = False
        res.rooms_visited = len(st.rooms_arrived)
        if t.SEARCHED in statuses:
            res.outcome = t.NOT_FOUND
            res.message = '%s not found at %d searched node(s) of %d in %d round(s)' % (
                res.object_name, statuses.count(t.SEARCHED), len(statuses), len(res.rounds))
        elif t.DETECT_FAILED in statuses:
            res.outcome = t.DETECTION_FAILED
            res.message = 'detection failed at every reached node: %s' % last_message(res.visits, t.DETECT_FAILED)
        elif t.NAV_FAILED in statuses or t.APPROACH_FAILED in statuses:
            res.outcome = t.NAVIGATION_FAILED
            res.message = 'no response node could be reached: %s' % last_message(
                res.visits, t.NAV_FAILED, t.APPROACH_FAILED)
        elif statuses and all(s == t.SKIPPED_LEVEL for s in statuses):
            res.outcome = t.OTHER_LEVEL
            res.message = 'every response node is on another level than the robot (%s): %s' % (
                self.current_level() or '?', ', '.join(sorted(set(v.node.level for v in res.visits))))
        else:
            res.outcome = t.NOT_FOUND
            res.message = '%s not found (%s)' % (res.object_name, ', '.join(statuses))
        skipped = [s for s in statuses if s != t.SEARCHED]
        if skipped and res.outcome == t.NOT_FOUND:
            res.message += '; skipped: %s' % ', '.join('%d %s' % (skipped.count(s), s) for s in sorted(set(skipped)))
        if st.other_level and res.outcome != t.OTHER_LEVEL:
            res.message += '; not searched on other levels: %s' % ', '.join(
                '%s (%s, level %s)' % (v.node.node_id, v.node.room_name, v.node.level) for v in st.other_level[:6])
