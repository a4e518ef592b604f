"""What the search executive needs from the robot, as small interfaces (the ROS side implements them with the
``retrieve_nodes`` service, ``osmag/approach_pose`` or the map, ``move_base``, ``detect_object``,
``osmag/path_lengths`` and ``change_level``; the evaluators and tests with in-process fakes).

``should_stop()`` turns true on preemption or when the goal's time is up: a step polls it while it waits,
cancels what it started and raises :class:`~osmag_llm.executive.types.Preempted`.  A step that finds the system
itself unusable (no tf, no move_base / detect_object server after the bounded wait) raises
:class:`~osmag_llm.executive.types.SystemUnavailable`: the search then ends with one SYSTEM_UNAVAILABLE outcome
instead of charging the failure to every response node.

Only ``Retriever.retrieve``, ``Approacher.approach``, ``Navigator.navigate`` and ``Detector.detect`` must be
implemented; every other method has a working default, so an implementation written for the first executive
(one answer, rank order) still runs unchanged.
"""
import logging
import math
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from osmag_llm.map.levels import same_level

from .types import Answer, DetectResult, NavResult, Pose2D, Preempted, ResponseNode

StopFn = Callable[[], bool]
log = logging.getLogger('osmag_llm.executive')
LookHint = Optional[Tuple[str, Tuple[float, float, float]]]     # (frame_id, (x, y, z)) or None
UNREACHABLE = -1.0


@dataclass
class RetrieveRequest:
    """One retrieval round (the fields of ``srv/RetrieveNodes.srv``)."""
    query: str
    mode: str = ''
    timeout_s: float = 30.0
    robot_level: str = ''                                       # '' = unknown
    exclude_node_ids: List[str] = field(default_factory=list)   # searched, not found: never answered again
    searched_room_ids: List[str] = field(default_factory=list)  # searched rooms: ranked lower
    max_rooms: int = 0                                          # 0 = the retriever's default (3)
    max_nodes_per_room: int = 0                                 # 0 = the retriever's default (3)
    round: int = 1                                              # 1 = the first answer


class Retriever(object):
    """The response nodes of a query.  ``map`` is what the executive's own steps read (the sweep, the covering
    views, the twins): None = they have none.  ``sweep`` turns the sweep on (``this_level_only``: the robot's level's
    rooms only)."""
    map = None
    sweep = False
    this_level_only = False
    _sweep_error = ''

    def use_map(self, osm_map) -> None:
        """Read ``osm_map`` from now on (the observation recorder hands over the merged map after each write, so the
        sweep, views and twins see what the retrieval server answers from)."""
        self.map = osm_map

    def retrieve(self, query: str, mode: str, timeout_s: float, should_stop: StopFn) -> Answer:
        """Response nodes, most likely first; raises RetrievalError (BadQuery for an unusable query)."""
        raise NotImplementedError

    def retrieve_round(self, request: RetrieveRequest, should_stop: StopFn) -> Answer:
        """A round with what was searched.  Default: :meth:`retrieve` with the excluded nodes dropped from the
        answer (a retriever that honours the exclusions itself overrides this)."""
        ans = self.retrieve(request.query, request.mode, request.timeout_s, should_stop)
        return drop_excluded(ans, request.exclude_node_ids)

    def sweep_rooms(self, query: str, object_name: str, robot_level: str, searched_room_ids: Sequence[str],
                    timeout_s: float) -> List[Tuple[ResponseNode, float]]:
        """The last round: every room not yet searched as a kind ``room`` node with the probability that the
        object is there (from the room type), most likely first: the rooms of ``map`` by the room-type
        probabilities of the offline model (``typing_model()``).  None without ``sweep`` or a map, or when the
        model cannot load (said once)."""
        if not self.sweep or self.map is None or self._sweep_error:
            return []
        try:
            from osmag_llm.retrieval.room_typing import room_type_probabilities
            probs = room_type_probabilities(self.map, query, *self.typing_model())
        except Exception as exc:  # noqa: BLE001 - no room typing: no sweep, said once
            self._sweep_error = '%s: %s' % (type(exc).__name__, exc)
            log.warning('executive: no sweep (room-type probabilities unavailable: %s)', self._sweep_error)
            return []
        from .local import sweep_nodes
        return sweep_nodes(self.map, probs, searched_room_ids, robot_level, self.this_level_only)

    def room_views(self, node: ResponseNode, radius_m: float, per_room: int) -> List[ResponseNode]:
        """The stops that search the room of a sweep's room ``node``: the views of :mod:`.coverage` over the room
        in the retriever's map (``self.map``, when it has one), else ``[node]``."""
        from .coverage import room_views
        osm_map = self.map
        return room_views(osm_map.area_by_sid(node.room_id) if osm_map is not None else None, node, radius_m,
                          per_room)

    def twins(self, nodes: Sequence[ResponseNode], object_name: str, query: str,
              robot_xy: Optional[Tuple[float, float]], max_rooms: int, skip_rooms: Sequence[str] = ()) \
            -> List[Tuple[ResponseNode, str]]:
        """Other instances of the answer's object, ``[(node, the answer room id it stands for)]``
        (:mod:`.twins`), from the retriever's ``map`` and the most likely room types of its offline model
        (``typing_model()``; its retriever is built once per map and shared with the sweep); none without a map."""
        osm_map = self.map
        if osm_map is None or max_rooms <= 0:
            return []
        from osmag_llm.retrieval.room_typing import most_likely_types
        from .twins import twins
        return twins(osm_map, nodes, object_name, query, most_likely_types(osm_map, *self.typing_model()), robot_xy,
                     max_rooms, skip_rooms)

    def transit_rooms(self) -> Dict[str, str]:
        """``{room stable id: 'corridor' | 'stairs' | 'elevator'}`` of ``map`` (:func:`.local.transit_kinds`: the
        usage tag, else the most likely room type of the offline model); ``{}`` without a map."""
        if self.map is None:
            return {}
        from .local import transit_kinds
        try:
            from osmag_llm.retrieval.room_typing import most_likely_types
            types = most_likely_types(self.map, *self.typing_model())
        except Exception as exc:  # noqa: BLE001 - no typing: the usage tags alone
            log.warning('executive: room types unavailable (%s: %s): transit areas by usage tag only',
                        type(exc).__name__, exc)
            types = {}
        return transit_kinds(self.map, types)

    def typing_model(self) -> Tuple[str, str]:
        """(model dir, cache dir) of the offline model that types the rooms ('' = the defaults)."""
        return '', ''


def drop_excluded(answer: Answer, exclude_node_ids: Sequence[str]) -> Answer:
    """``answer`` without the nodes whose id is in ``exclude_node_ids`` (message notes how many were dropped)."""
    ex = set(exclude_node_ids or ())
    if not ex:
        return answer
    kept = [n for n in answer.nodes if n.node_id not in ex]
    dropped = len(answer.nodes) - len(kept)
    msg = answer.message
    if dropped:
        msg = (msg + '; ' if msg else '') + 'dropped %d searched node(s)' % dropped
    return Answer(kept, answer.ok, msg, answer.backend, answer.fallback_used)


def first_rooms(nodes: Sequence[ResponseNode], searched_room_ids: Sequence[str], max_rooms: int
                ) -> List[ResponseNode]:
    """The nodes of the first ``max_rooms`` rooms of ``nodes`` (answer order), rooms already searched last.

    Used when a retriever that ignores exclusions was asked for more rooms: after the searched nodes are dropped,
    the answer is cut back to the rooms a round may hold."""
    searched = set(searched_room_ids or ())
    keep, rooms = [], []
    for n in sorted(nodes, key=lambda n: n.room_id in searched):
        if n.room_id not in rooms:
            rooms.append(n.room_id)
        if rooms.index(n.room_id) < max_rooms:
            keep.append(n)
    return keep


class Approacher(object):
    def approach(self, node: ResponseNode, timeout_s: float) -> Pose2D:
        """Where the robot should stand to look at ``node``; raises StepError when there is no such pose."""
        raise NotImplementedError


class Navigator(object):
    def navigate(self, pose: Pose2D, timeout_s: float, should_stop: StopFn) -> NavResult:
        """Drive to ``pose``; NavResult(ok=False, message) when it cannot (or not within ``timeout_s``).
        ``should_stop`` also turns true when a detection on the way hit: the navigator then stops the robot
        where it is and returns (the executive confirms the hit)."""
        raise NotImplementedError

    def robot_pose(self) -> Optional[Pose2D]:
        """The robot's pose in the map's frame, None when unknown (then the cost order uses the last goal)."""
        return None

    def can_change_level(self) -> bool:
        """True when :meth:`change_level` can take the robot to another level."""
        return False

    def change_level(self, to_level: str, timeout_s: float, should_stop: StopFn) -> NavResult:
        """Take the robot to ``to_level`` (through a connector area: the ``ChangeLevel`` action)."""
        return NavResult(False, 'this navigator cannot change level')


class PathLengths(object):
    """Planned path lengths from one start to many goals (``osmag/path_lengths``), ``UNREACHABLE`` (-1) for a goal
    without a path.  ``start_level`` / ``goal_levels`` '' = the robot's level."""

    def lengths(self, start: Pose2D, goals: Sequence[Pose2D], start_level: str = '',
                goal_levels: Optional[Sequence[str]] = None, timeout_s: float = 5.0) -> List[float]:
        raise NotImplementedError


class EuclideanPathLengths(PathLengths):
    """Straight-line distances (the fallback when no planner answers); a goal on another level costs
    ``level_change_m`` more."""

    def __init__(self, level_change_m: float = 30.0):
        self.level_change_m = float(level_change_m)

    def lengths(self, start, goals, start_level='', goal_levels=None, timeout_s=5.0):
        out = []
        for i, g in enumerate(goals):
            d = math.hypot(g.x - start.x, g.y - start.y)
            gl = goal_levels[i] if goal_levels and i < len(goal_levels) else ''
            if gl and start_level and not same_level(gl, start_level):
                d += self.level_change_m
            out.append(d)
        return out


def lengths_or_straight(primary: Optional[PathLengths], fallback: PathLengths, start: Pose2D,
                        goals: Sequence[Pose2D], start_level: str = '', goal_levels: Optional[Sequence[str]] = None,
                        timeout_s: float = 5.0, what: str = 'the cost order') -> List[float]:
    """The planner's (``primary``) lengths, or ``fallback``'s when there is none or it fails; the failure is said
    once per ``primary`` object (its ``fallback_logged``).  Preempted passes through."""
    if primary is not None:
        try:
            out = [float(d) for d in primary.lengths(start, goals, start_level, goal_levels, timeout_s)]
            if len(out) != len(goals):
                raise ValueError('%d lengths for %d goals' % (len(out), len(goals)))
            return out
        except Preempted:
            raise
        except Exception as exc:  # noqa: BLE001 - any failure of the service: straight lines, logged once
            if not getattr(primary, 'fallback_logged', False):
                log.warning('executive: path lengths unavailable (%s): Euclidean distances for %s', exc, what)
                try:
                    primary.fallback_logged = True
                except AttributeError:
                    pass
    return [float(d) for d in fallback.lengths(start, goals, start_level, goal_levels)]


class Detector(object):
    def detect(self, object_name: str, look_hint: LookHint, timeout_s: float, should_stop: StopFn) -> DetectResult:
        """Look for the object from where the robot stands; DetectResult(ok=False) when the detection failed."""
        raise NotImplementedError

    # ---- detection on the way (DetectObject mode WATCH); default: none
    def watch_start(self, object_name: str, timeout_s: float) -> bool:
        """Start checking the forward camera stream while driving; False when this detector cannot."""
        return False

    def watch_hit(self) -> Optional[DetectResult]:
        """The hit of the running watch, None while there is none (polled by the navigation's ``should_stop``)."""
        return None

    def watch_stop(self) -> None:
        """End the running watch (idempotent)."""


class ObservationSink(object):
    """Where the search's outcomes go (the observations file beside the map, docs/executive.md)."""

    def seen(self, node: ResponseNode, object_name: str, position: Tuple[float, float, float], level: str,
             confidence: float, frame_id: str = '') -> None:
        """The object was seen at ``position`` (in ``frame_id``; '' = the node's frame), from response node
        ``node``."""

    def missed(self, node: ResponseNode, object_name: str) -> None:
        """The robot looked at ``node`` (where the map puts it) and did not see it."""

    def commit(self) -> str:
        """Write what was recorded; '' when it worked (or nothing to write), else the failure in one line."""
        return ''


class SystemCheck(object):
    """Before a search: wait (bounded) until tf map<->base, the map and the servers are there."""

    def wait_ready(self, timeout_s: float, should_stop: StopFn) -> str:
        """'' when ready, else what is missing after the wait (the search ends SYSTEM_UNAVAILABLE)."""
        return ''
