"""Data of the search executive (ROS-free): response nodes, poses, step results, the search result, outcomes.

Outcome constants equal those of ``action/FindObject.action`` (a test checks it).
"""
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

from osmag_llm.map.levels import on_level

# ---- outcomes (FindObject.action) -------------------------------------------------------------------------------
SUCCESS = 0             # found; result.node / result.position say where
NOT_FOUND = 1           # every usable response node was searched; the object was not seen
RETRIEVAL_FAILED = 2    # retrieve_nodes failed, timed out, or answered no node
NAVIGATION_FAILED = 3   # no response node could be reached (approach pose or move_base failed for every one)
DETECTION_FAILED = 4    # nodes were reached but detect_object failed (camera, head, detector errors) at every one
PREEMPTED = 5           # the goal was cancelled
TIMEOUT = 6             # the goal's overall time limit ran out
BAD_QUERY = 7           # empty or unusable query
OTHER_LEVEL = 8         # every response node is on a level the robot is not on
INTERNAL_ERROR = 9      # a bug: the message says what
BAD_GOAL = 10           # a goal field out of range (budget, timeout): nothing moved
BUDGET_EXHAUSTED = 11   # budget_rooms or budget_distance_m spent before the object was found
SYSTEM_UNAVAILABLE = 12  # a systemic failure (no tf, no navigator, no detector) after a bounded wait

OUTCOME_NAMES = {SUCCESS: 'SUCCESS', NOT_FOUND: 'NOT_FOUND', RETRIEVAL_FAILED: 'RETRIEVAL_FAILED',
                 NAVIGATION_FAILED: 'NAVIGATION_FAILED', DETECTION_FAILED: 'DETECTION_FAILED', PREEMPTED: 'PREEMPTED',
                 TIMEOUT: 'TIMEOUT', BAD_QUERY: 'BAD_QUERY', OTHER_LEVEL: 'OTHER_LEVEL',
                 INTERNAL_ERROR: 'INTERNAL_ERROR', BAD_GOAL: 'BAD_GOAL', BUDGET_EXHAUSTED: 'BUDGET_EXHAUSTED',
                 SYSTEM_UNAVAILABLE: 'SYSTEM_UNAVAILABLE'}

# ---- states (feedback.state) ------------------------------------------------------------------------------------
RETRIEVING = 'RETRIEVING'
APPROACHING = 'APPROACHING'     # computing the approach pose of a node
NAVIGATING = 'NAVIGATING'
DETECTING = 'DETECTING'
CHANGING_LEVEL = 'CHANGING_LEVEL'  # riding a level connector (ChangeLevel action)
DONE = 'DONE'

# ---- per-node visit status ----------------------------------------------------------------------------------------
FOUND = 'found'
SEARCHED = 'not_found'              # detection ran, nothing confirmed
APPROACH_FAILED = 'approach_failed'
NAV_FAILED = 'navigation_failed'
DETECT_FAILED = 'detection_failed'
SKIPPED_LEVEL = 'skipped_other_level'
SKIPPED_REVISIT = 'skipped_already_searched'
PENDING = 'pending'
INTERRUPTED = 'interrupted'         # preempted or timed out during this node
SKIPPED_BUDGET = 'skipped_budget'   # not searched: the budget was spent
SKIPPED_MOVED = 'skipped_moved'     # not searched: the object moved, the sweep took over (~sweep_moved_early)

# ---- how a retrieval round ended (SearchResult.rounds) -----------------------------------------------------------
ROUND_FOUND = 'found'
ROUND_EXHAUSTED = 'nodes exhausted'
ROUND_BUDGET = 'budget spent'
ROUND_MOVED = 'object moved'        # every map node of the object searched: on to the sweep
ROUND_EMPTY = 'no new node'
ROUND_INTERRUPTED = 'interrupted'
ROUND_SYSTEM = 'system unavailable'


def outcome_name(outcome: int) -> str:
    return OUTCOME_NAMES.get(outcome, str(outcome))


class StepError(Exception):
    """A step failed for this node (the executive moves on to the next one)."""


class RetrievalError(Exception):
    """retrieve_nodes failed: the search cannot start."""


class BadQuery(RetrievalError):
    """The retriever refused the query (empty, too long, ...)."""
    bad_query = True


class Preempted(Exception):
    """The goal was cancelled while a step ran."""


class SystemUnavailable(Exception):
    """A systemic failure (no tf, no navigator / detector server after the bounded wait): the search ends with
    SYSTEM_UNAVAILABLE instead of charging it to each response node."""


@dataclass
class ResponseNode:
    """One node of a retrieval answer (as msg/ResponseNode.msg), position in ``frame_id``."""
    room_id: str
    room_name: str
    level: str
    node_id: str
    kind: str                   # object | viewpoint | room
    label: str
    x: float
    y: float
    z: float = 0.0
    rank: int = 0
    frame_id: str = 'osmag'
    raw: object = None          # the message it came from (the ROS side returns it in the result)

    def levels(self) -> List[str]:
        return [lv.strip() for lv in self.level.split(';') if lv.strip()]

    def on_level(self, level: str) -> bool:
        """True when the node is on ``level`` ("2" = "2.0"), or either level is unknown ('')."""
        lv = self.levels()
        return not level or not lv or on_level(lv, level)


@dataclass
class Answer:
    nodes: List[ResponseNode]
    ok: bool = True
    message: str = ''
    backend: str = ''
    fallback_used: bool = False


@dataclass
class Pose2D:
    x: float
    y: float
    yaw: float
    frame_id: str = 'osmag'
    source: str = ''            # service | viewpoint | object | room | node
    message: str = ''


@dataclass
class NavResult:
    ok: bool
    message: str = ''


@dataclass
class DetectResult:
    found: bool
    ok: bool = True             # False: the detection itself failed (camera / head / detector error)
    outcome_name: str = ''
    message: str = ''
    position: Optional[Tuple[float, float, float]] = None
    frame_id: str = ''
    confidence: float = 0.0
    views_checked: int = 0
    raw: object = None


@dataclass
class Visit:
    node: ResponseNode
    status: str = PENDING
    message: str = ''
    pose: Optional[Pose2D] = None
    path_length_m: float = 0.0
    duration_s: float = 0.0
    round: int = 1                  # the retrieval round that answered this node
    on_the_way: bool = False        # found while driving towards this node


@dataclass
class Round:
    """One retrieval round: its answer's rooms and nodes and why it ended."""
    index: int                      # 1 = the first answer
    source: str = 'retrieval'       # retrieval | sweep
    room_ids: List[str] = field(default_factory=list)
    room_names: List[str] = field(default_factory=list)
    node_ids: List[str] = field(default_factory=list)
    ended: str = ''                 # ROUND_*
    message: str = ''

    def line(self) -> str:
        return 'round %d (%s): rooms [%s] nodes [%s]: %s%s' % (
            self.index, self.source, ', '.join(self.room_names), ', '.join(self.node_ids), self.ended or '-',
            ' - %s' % self.message if self.message else '')


@dataclass
class SearchResult:
    found: bool = False
    outcome: int = INTERNAL_ERROR
    message: str = ''
    object_name: str = ''
    node: Optional[ResponseNode] = None
    detection: Optional[DetectResult] = None
    nodes_visited: int = 0          # nodes where the robot arrived (and looked, or tried to)
    path_length_m: float = 0.0
    elapsed_s: float = 0.0
    visits: List[Visit] = field(default_factory=list)
    answer: Optional[Answer] = None     # the first round's answer
    rounds: List[Round] = field(default_factory=list)
    rooms_visited: int = 0              # distinct rooms where the robot arrived at a node
    found_on_the_way: bool = False      # seen while driving, confirmed by a detection at that pose
    observation_message: str = ''       # '' or why the observations could not be written

    @property
    def outcome_name(self) -> str:
        return outcome_name(self.outcome)
