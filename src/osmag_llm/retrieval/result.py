"""Result data classes of a retrieval: what ``srv/RetrieveNodes.srv`` returns, ROS-free.

Outcome codes equal the service's constants (``RetrieveNodes.SUCCESS`` ...); the node kinds equal
``ResponseNode.OBJECT / VIEWPOINT / ROOM``.
"""
from dataclasses import asdict, dataclass, field
from typing import Any, Dict, List, Optional

# outcome codes (srv/RetrieveNodes.srv)
SUCCESS = 0
NO_MATCH = 1
BACKEND_ERROR = 2
BAD_QUERY = 3
MAP_ERROR = 4
OUTCOME_NAMES = {SUCCESS: "SUCCESS", NO_MATCH: "NO_MATCH", BACKEND_ERROR: "BACKEND_ERROR", BAD_QUERY: "BAD_QUERY",
                 MAP_ERROR: "MAP_ERROR"}

# node kinds (msg/ResponseNode.msg)
KIND_OBJECT = "object"
KIND_VIEWPOINT = "viewpoint"
KIND_ROOM = "room"

MODES = ("one_stage", "two_stage", "auto")


@dataclass
class ResponseNode:
    room_id: str            # stable short id of the room
    room_name: str
    level: str              # the room's level string ("1", "1;2")
    node_id: str            # stable short id of the node (== room_id for kind "room")
    kind: str               # object | viewpoint | room
    label: str              # object name, the viewpoint's observed list, or the room name
    x: float                # osmag frame, metres (the node itself; a room: a point inside it)
    y: float
    z: float = 0.0
    rank: int = 0           # 1 = most likely

    def to_dict(self) -> Dict[str, Any]:
        return asdict(self)


@dataclass
class RetrievalResult:
    query: str
    nodes: List[ResponseNode] = field(default_factory=list)   # grouped by room, rooms by decreasing likelihood
    reasoning: str = ""
    backend: str = ""                 # "offline" | "openai:<model>" (the one that produced the nodes)
    fallback_used: bool = False
    tokens_in: int = 0
    tokens_out: int = 0
    latency_s: float = 0.0
    outcome: int = SUCCESS
    message: str = ""
    mode: str = ""                    # one_stage | two_stage | offline
    cached: bool = False
    warnings: List[str] = field(default_factory=list)
    notes: List[str] = field(default_factory=list)   # what was not used / understood differently (srv notes)
    prompt_tokens_estimated: Optional[int] = None   # our own count of the prompt (tiktoken or estimate)
    invalid_ids: int = 0              # ids in the LLM's raw answers that are not in the map / not in their room

    @property
    def outcome_name(self) -> str:
        return OUTCOME_NAMES.get(self.outcome, str(self.outcome))

    @property
    def ok(self) -> bool:
        return self.outcome == SUCCESS

    def rooms(self) -> List[str]:
        """Room ids in answer order."""
        out = []  # type: List[str]
        for n in self.nodes:
            if n.room_id not in out:
                out.append(n.room_id)
        return out

    def room_names(self) -> List[str]:
        out = []  # type: List[str]
        for n in self.nodes:
            if n.room_name not in out:
                out.append(n.room_name)
        return out

    def to_dict(self) -> Dict[str, Any]:
        d = asdict(self)
        d["outcome_name"] = self.outcome_name
        return d

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "RetrievalResult":
        d = dict(d)
        d.pop("outcome_name", None)
        nodes = [ResponseNode(**n) for n in d.pop("nodes", [])]
        known = set(cls.__dataclass_fields__)  # type: ignore[attr-defined]
        return cls(nodes=nodes, **{k: v for k, v in d.items() if k in known})
