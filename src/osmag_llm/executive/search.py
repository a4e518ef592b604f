"""The search executive's state machine (ROS-free): query -> response nodes -> for each node in order:
approach pose -> navigate -> detect -> stop at the first found.

    RETRIEVING ─▶ for each node:  [other level? skip] ─▶ APPROACHING ─▶ [searched from here already? skip]
                                  ─▶ NAVIGATING ─▶ DETECTING ─▶ found: DONE (SUCCESS)
    failures per node (no approach pose, navigation failed, detection error) skip to the next node;
    after the last node: NOT_FOUND / NAVIGATION_FAILED / DETECTION_FAILED / OTHER_LEVEL (the first that applies
    in the order: any node searched, any navigation tried, any detection tried, all on other levels).

Preemption and the overall time limit are checked before every step and polled by the steps themselves
(``should_stop``); each step has its own timeout.  Nothing raises out of :meth:`SearchExecutive.run`.
"""
import logging
import math
import time
from dataclasses import dataclass
from typing import Callable, List, Optional

from . import types as t
from .interfaces import (Approacher, Detector, EuclideanPathLengths, LookHint, Navigator, ObservationSink, PathLengths,
                         Retriever, SystemCheck)

log = logging.getLogger('osmag_llm.executive')


@dataclass
class ExecutiveConfig:
    retrieve_timeout_s: float = 30.0        # per retrieve_nodes call
    approach_timeout_s: float = 5.0         # per approach pose
    navigation_timeout_s: float = 120.0     # per move_base goal
    detection_timeout_s: float = 60.0       # per detect_object goal
    total_timeout_s: float = 0.0            # whole goal (0 = none)
    max_nodes: int = 0                      # search at most this many response nodes (0 = all)
    skip_other_levels: bool = True          # nodes not on the robot's level are skipped (no level change)
    revisit_radius_m: float = 0.3           # skip a node whose approach pose is this close to one searched already
    revisit_yaw_rad: float = 0.8            # ... and turned less than this from it
    viewpoint_hint_distance_m: float = 1.5  # look hint of a viewpoint: this far ahead of its pose
    hint_height_m: float = 0.75             # height of viewpoint look hints, and of object hints without z
    object_look_hint: bool = True           # object nodes: look at the node first
    # ---- search past the first answer (docs/executive.md, "Rounds and budget")
    budget_rooms: int = 12                  # rooms the search may visit (a goal's 0 = this; 0 here = no limit)
    budget_distance_m: float = 0.0          # metres the search may drive (a goal's 0 = this; 0 here = no limit)
    max_rounds: int = 6                     # retrieval rounds before the sweep (1 = the first answer only)
    sweep: bool = True                      # a last round over the remaining rooms by room-type probability
    order: str = 'cost'                     # cost: likelihood against travel cost; rank: the answer's order
    rank_decay: float = 0.6                 # likelihood of the answer's k-th room ~ rank_decay ** (k - 1)
    room_search_cost_m: float = 8.0         # cost of searching a room, in metres of travel (cost order)
    level_change_cost_m: float = 30.0       # extra cost of a room on another level (cost order)
    on_the_way: bool = True                 # watch the camera while driving (when the detector can)
    system_wait_s: float = 30.0             # bounded wait for tf / map / servers before a search
    record_observations: bool = True        # tell the observation sink (when there is one) what was seen / missed

    @classmethod
    def from_dict(cls, d):
        cfg = cls()
        for k, v in (d or {}).items():
            if not hasattr(cfg, k):
                raise ValueError('unknown executive parameter %r' % k)
            cur = getattr(cfg, k)
            try:
                setattr(cfg, k, type(cur)(v) if not isinstance(cur, bool) else _as_bool(v, k))
            except (TypeError, ValueError):
                raise ValueError('executive parameter %s: %r is not a %s' % (k, v, type(cur).__name__))
        for k in ('retrieve_timeout_s', 'approach_timeout_s', 'navigation_timeout_s', 'detection_timeout_s'):
            if getattr(cfg, k) <= 0:
                raise ValueError('executive parameter %s must be > 0' % k)
        for k in ('budget_rooms', 'budget_distance_m', 'max_rounds', 'room_search_cost_m', 'level_change_cost_m',
                  'system_wait_s', 'total_timeout_s', 'max_nodes'):
            v = getattr(cfg, k)
            if not math.isfinite(v) or v < 0:
                raise ValueError('executive parameter %s must be finite and >= 0, got %r' % (k, v))
        if cfg.order not in ('cost', 'rank'):
            raise ValueError("executive parameter order must be 'cost' or 'rank', got %r" % cfg.order)
        if not 0.0 < cfg.rank_decay <= 1.0:
            raise ValueError('executive parameter rank_decay must be in (0, 1], got %r' % cfg.rank_decay)
        return cfg


def _as_bool(v, k):
    if isinstance(v, bool):
        return v
    if isinstance(v, str) and v.lower() in ('true', 'false', '1', '0', 'yes', 'no'):
        return v.lower() in ('true', '1', 'yes')
    if isinstance(v, int):
        return bool(v)
    raise ValueError(k)


def object_of_query(query: str, room_names=()) -> str:
    """The object to look for in a query: fillers and levels removed, and a trailing room phrase ("in the kitchen")
    when it names one of ``room_names`` or shares a word with one: "find the pillow in the living room" -> "pillow".
    """
    from osmag_llm.retrieval.query import BadQuery, accept_room, parse_query
    try:
        pq = parse_query(query)
    except BadQuery:
        return query.strip()
    names = [n.lower().replace('_', ' ') for n in room_names if n]
    room_words = set(w for n in names for w in n.split() if len(w) > 2)
    generic = {'room', 'rooms', 'area', 'the', 'floor', 'level'}
    for start, phrase in pq.candidates:
        low = phrase.lower()
        words = set(low.split())
        if any(low == n or low in n or n in low for n in names) or (words & room_words) - generic:
            accept_room(pq, start, phrase)
            break
    return pq.object.strip() or query.strip()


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
                 system_check: Optional[SystemCheck] = None):
        self.retriever = retriever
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

    # ------------------------------------------------------------------ helpers
    def _progress(self, state, index, result):
        if self.on_progress is not None:
            try:
                self.on_progress(state, index, result)
            except Exception:  # noqa: BLE001 - a broken feedback publisher must not end the search
                log.exception('executive: progress callback failed')

    def run(self, query: str, mode: str = '', object_name: str = '',
            should_stop: Optional[Callable[[], bool]] = None) -> t.SearchResult:
        start = self.clock()
        odo0 = self._odo()
        res = t.SearchResult()
        stop_requested = should_stop or (lambda: False)
        deadline = start + self.cfg.total_timeout_s if self.cfg.total_timeout_s > 0 else float('inf')

        def expired():
            return self.clock() >= deadline

        def stop():
            return bool(stop_requested()) or expired()

        def remaining(cap):
            return max(0.01, min(cap, deadline - self.clock()))

        try:
            self._run(query, mode, object_name, res, stop, stop_requested, expired, remaining)
        except t.Preempted as exc:
            self._interrupted(res, stop_requested, expired, str(exc))
        except Exception as exc:  # noqa: BLE001 - the action must answer, whatever happened
            log.exception('executive: search for %r failed', query)
            res.outcome, res.found = t.INTERNAL_ERROR, False
            res.message = 'internal error: %s: %s' % (type(exc).__name__, exc)
        res.elapsed_s = self.clock() - start
        res.path_length_m = max(0.0, self._odo() - odo0)
        self._progress(t.DONE, -1, res)
        return res

    def _odo(self):
        try:
            return float(self.odometer())
        except Exception:  # noqa: BLE001
            return 0.0

    def _interrupted(self, res, stop_requested, expired, message):
        if stop_requested():
            res.outcome, res.message = t.PREEMPTED, 'preempted' + (': %s' % message if message else '')
        elif expired():
            res.outcome = t.TIMEOUT
            res.message = 'the search took longer than total_timeout_s %.0f s%s' % (
                self.cfg.total_timeout_s, ' (%s)' % message if message else '')
        else:
            res.outcome, res.message = t.PREEMPTED, message or 'preempted'
        res.found = False

    def _check(self, stop, stop_requested, expired, step):
        if stop():
            raise t.Preempted('before %s' % step)

    def _run(self, query, mode, object_name, res, stop, stop_requested, expired, remaining):
        cfg = self.cfg
        if not query or not query.strip():
            res.outcome, res.message = t.BAD_QUERY, 'empty query'
            return
        # ---- retrieve
        self._progress(t.RETRIEVING, -1, res)
        self._check(stop, stop_requested, expired, 'retrieval')
        try:
            answer = self.retriever.retrieve(query, mode, remaining(cfg.retrieve_timeout_s), stop)
        except t.Preempted:
            raise
        except t.RetrievalError as exc:
            if stop():
                raise t.Preempted('during retrieval')
            bad = getattr(exc, 'bad_query', False)
            res.outcome = t.BAD_QUERY if bad else t.RETRIEVAL_FAILED
            res.message = 'retrieval failed: %s' % exc
            return
        res.answer = answer
        nodes = list(answer.nodes)
        if cfg.max_nodes > 0:
            nodes = nodes[:cfg.max_nodes]
        if not nodes:
            res.outcome = t.RETRIEVAL_FAILED
            res.message = 'retrieval answered no node%s' % (': %s' % answer.message if answer.message else '')
            return
        res.object_name = object_name.strip() or object_of_query(query, [n.room_name for n in nodes])
        res.visits = [t.Visit(n) for n in nodes]
        log.info('executive: looking for %r at %d response nodes (%s)', res.object_name, len(nodes),
                 ', '.join('%s/%s' % (n.room_name, n.node_id) for n in nodes))
        searched = []   # poses where a detection ran to the end

        for i, visit in enumerate(res.visits):
            node = visit.node
            t0, odo0 = self.clock(), self._odo()
            try:
                self._visit(i, visit, res, searched, stop, stop_requested, expired, remaining)
            except t.Preempted:
                visit.status = t.INTERRUPTED
                visit.duration_s = self.clock() - t0
                visit.path_length_m = max(0.0, self._odo() - odo0)
                raise
            visit.duration_s = self.clock() - t0
            visit.path_length_m = max(0.0, self._odo() - odo0)
            log.info('executive: node %d/%d %s (%s, %s): %s%s', i + 1, len(nodes), node.node_id, node.room_name,
                     node.label[:40], visit.status, ' - %s' % visit.message if visit.message else '')
            if visit.status == t.FOUND:
                return

        statuses = [v.status for v in res.visits]
        res.found = False
        if t.SEARCHED in statuses:
            res.outcome = t.NOT_FOUND
            res.message = '%s not found at %d searched node(s) of %d' % (
                res.object_name, statuses.count(t.SEARCHED), len(statuses))
        elif t.DETECT_FAILED in statuses:
            res.outcome = t.DETECTION_FAILED
            res.message = 'detection failed at every reached node: %s' % _last_message(res.visits, t.DETECT_FAILED)
        elif t.NAV_FAILED in statuses or t.APPROACH_FAILED in statuses:
            res.outcome = t.NAVIGATION_FAILED
            res.message = 'no response node could be reached: %s' % _last_message(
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

    def _visit(self, i, visit, res, searched, stop, stop_requested, expired, remaining):
        cfg = self.cfg
        node = visit.node
        level = self.current_level()
        if cfg.skip_other_levels and level and node.levels() and level not in node.levels():
            visit.status = t.SKIPPED_LEVEL
            visit.message = 'on level %s, the robot is on level %s' % (node.level, level)
            self._progress(t.APPROACHING, i, res)
            return
        # ---- approach pose
        self._progress(t.APPROACHING, i, res)
        self._check(stop, stop_requested, expired, 'the approach pose of %s' % node.node_id)
        try:
            pose = self.approacher.approach(node, remaining(cfg.approach_timeout_s))
        except t.StepError as exc:
            visit.status, visit.message = t.APPROACH_FAILED, 'no approach pose: %s' % exc
            return
        visit.pose = pose
        for p in searched:
            if p.frame_id == pose.frame_id and math.hypot(p.x - pose.x, p.y - pose.y) <= cfg.revisit_radius_m \
                    and abs(math.atan2(math.sin(p.yaw - pose.yaw), math.cos(p.yaw - pose.yaw))) <= cfg.revisit_yaw_rad:
                visit.status = t.SKIPPED_REVISIT
                visit.message = 'searched from (%.2f, %.2f) already' % (p.x, p.y)
                return
        # ---- navigate
        self._progress(t.NAVIGATING, i, res)
        self._check(stop, stop_requested, expired, 'navigating to %s' % node.node_id)
        nav = self.navigator.navigate(pose, remaining(cfg.navigation_timeout_s), stop)
        if stop():
            raise t.Preempted('while navigating to %s' % node.node_id)
        if not nav.ok:
            visit.status, visit.message = t.NAV_FAILED, nav.message or 'navigation failed'
            return
        res.nodes_visited += 1
        # ---- detect
        self._progress(t.DETECTING, i, res)
        self._check(stop, stop_requested, expired, 'detecting at %s' % node.node_id)
        det = self.detector.detect(res.object_name, look_hint(node, pose, cfg), remaining(cfg.detection_timeout_s),
                                   stop)
        if stop() and not det.found:
            raise t.Preempted('while detecting at %s' % node.node_id)
        if det.found:
            visit.status = t.FOUND
            visit.message = det.message
            res.found, res.outcome, res.node, res.detection = True, t.SUCCESS, node, det
            where = ('at (%.2f, %.2f, %.2f) in %s' % (det.position + (det.frame_id,))
                     if det.position is not None else 'without a 3D position')
            res.message = 'found %s %s, from response node #%d %s (%s, %s)' % (
                res.object_name, where, i + 1, node.node_id, node.kind, node.room_name)
            return
        if not det.ok:
            visit.status = t.DETECT_FAILED
            visit.message = '%s: %s' % (det.outcome_name or 'error', det.message)
            return
        visit.status, visit.message = t.SEARCHED, det.message
        searched.append(pose)


def _last_message(visits: List[t.Visit], *statuses) -> str:
    msgs = [v.message for v in visits if v.status in statuses and v.message]
    return msgs[-1] if msgs else '-'
