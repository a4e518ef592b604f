"""The JSON answer of the LLM: its schema, parsing and the validation rules.

Answer format (one-stage and stage 2)::

    {"reasoning": "short sentence", "rooms": [{"room_id": "r62b314", "nodes": ["ode68e5", "vc5c23a"]}, ...]}

Stage 1 answers the same shape without ``nodes``.  Rules applied by :func:`validate_answer`, in order:

1. the text must hold JSON (plain, inside markdown fences, or embedded in prose); a bare list is read as ``rooms``;
2. the top level must match :data:`ANSWER_SCHEMA` (jsonschema): an object with a ``rooms`` array;
   a room entry that does not match :data:`ROOM_SCHEMA` is dropped (noted);
3. ``room_id`` must be a room's stable id (an exact, unique room name is accepted too); unknown rooms are dropped;
4. node ids not in the map are dropped (never navigate to a hallucinated node); a node listed under another room
   is moved to its own room; the room's id given as a node means "the room itself";
5. duplicate rooms are merged, duplicate nodes dropped (first occurrence wins);
6. the answer is cut to ``max_rooms`` rooms and ``max_nodes_per_room`` nodes per room;
7. a room left without nodes is returned as the room itself (kind ``room``).
If no room survives, :class:`AnswerError` says why (the retry message quotes it).
"""
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

from ..llm.jsonparse import NotJSON, extract_json
from .mapindex import MapIndex

NODE_ITEM_SCHEMA = {
    "anyOf": [
        {"type": "string"},
        {"type": "object", "properties": {"id": {"type": "string"}, "node_id": {"type": "string"}}},
    ]
}
ROOM_SCHEMA = {
    "type": "object",
    "properties": {
        "room_id": {"type": "string", "minLength": 1},
        "nodes": {"type": "array"},         # items: node ids (str) or {"id": ...}; others are dropped one by one
    },
    "required": ["room_id"],
}
ANSWER_SCHEMA = {
    "type": "object",
    "properties": {
        "rooms": {"type": "array"},         # entries are checked one by one against ROOM_SCHEMA
    },
    "required": ["rooms"],
}


REASONING_MAX_CHARS = 300   # bounded, so a constrained decoder cannot ramble past max_tokens


def response_schema(max_rooms: int, max_nodes: int, with_nodes: bool = True,
                    rooms: Optional[Dict[str, List[str]]] = None) -> Dict[str, Any]:
    """The schema sent as ``response_format`` (structured output; servers with guided decoding enforce it).
    Strict-mode shape: every property required, ``additionalProperties: false``.  ``rooms`` (room id -> its node
    ids) constrains the ids: room ids as an enum (stage 1), or one alternative per room whose node ids are that
    room's enum (one stage, stage 2), so a constrained decoder can only pair a node with its own room."""
    def room_entry(room_ids: Optional[List[str]], node_ids: Optional[List[str]]) -> Dict[str, Any]:
        rid = {"type": "string"}  # type: Dict[str, Any]
        if room_ids is not None:
            rid = {"type": "string", "enum": list(room_ids)}
        e = {"type": "object", "properties": {"room_id": rid}, "required": ["room_id"],
             "additionalProperties": False}  # type: Dict[str, Any]
        if with_nodes:
            items = {"type": "string"}  # type: Dict[str, Any]
            if node_ids is not None:
                items = {"type": "string", "enum": list(node_ids)} if node_ids else {"type": "string"}
            arr = {"type": "array", "items": items, "maxItems": int(max_nodes) if node_ids != [] else 0}
            e["properties"]["nodes"] = arr
            e["required"] = ["room_id", "nodes"]
        return e

    if rooms is None:
        item = room_entry(None, None)
    elif not with_nodes:
        item = room_entry(sorted(rooms), None)
    else:
        item = {"anyOf": [room_entry([r], rooms[r]) for r in sorted(rooms)]}
    return {"type": "object",
            "properties": {"rooms": {"type": "array", "items": item, "minItems": 1, "maxItems": int(max_rooms)},
                           "reasoning": {"type": "string", "maxLength": REASONING_MAX_CHARS}},
            "required": ["reasoning", "rooms"], "additionalProperties": False}


def count_invalid_ids(text: str, ix: MapIndex, allowed_rooms: Optional[List[str]] = None) -> Tuple[int, List[str]]:
    """Ids in a raw answer that are not usable as given, before any repair: room ids that are not rooms of the map
    (or not among ``allowed_rooms``), node ids not in the map, and nodes listed under a room that is not theirs.
    ``(count, the ids)``; an answer that is no JSON counts 0 (it has no ids)."""
    try:
        data = parse_answer_json(text)
    except AnswerError:
        return 0, []
    bad = []  # type: List[str]
    if not isinstance(data, dict) or not isinstance(data.get("rooms"), list):
        return 0, []
    for item in data["rooms"]:
        if not isinstance(item, dict):
            continue
        rid = item.get("room_id")
        rid = rid.strip() if isinstance(rid, str) else ""
        room_ok = rid in ix.room_by_sid and (allowed_rooms is None or rid in allowed_rooms)
        if not room_ok:
            bad.append(rid or "(no room id)")
        nodes = item.get("nodes", [])
        for raw in nodes if isinstance(nodes, list) else []:
            nid = _node_ref(raw)
            if not nid or nid == rid:
                continue
            s = ix.node_by_sid.get(nid)
            if s is None or (room_ok and ix.room_of(s).sid != rid):
                bad.append(nid)
    return len(bad), bad


EXAMPLE_IDS = ("rXXXXXX", "oXXXXXX", "vXXXXXX", "<r...>", "<o...>", "<v...>")


class AnswerError(ValueError):
    """Nothing usable in the answer; the message is fed back to the LLM on the retry."""


@dataclass
class RoomChoice:
    room_sid: str
    node_sids: List[str] = field(default_factory=list)   # empty = the room itself


@dataclass
class ParsedAnswer:
    rooms: List[RoomChoice]
    reasoning: str = ""
    notes: List[str] = field(default_factory=list)       # what was dropped / repaired


_validators = {}  # type: Dict[str, Any]


def _validator(name: str, schema: Dict[str, Any]):
    v = _validators.get(name)
    if v is None:
        try:
            import jsonschema
        except ImportError:
            v = False
        else:
            cls = jsonschema.validators.validator_for(schema)
            v = cls(schema)
        _validators[name] = v
    return v


def _schema_errors(name: str, schema: Dict[str, Any], value: Any) -> List[str]:
    v = _validator(name, schema)
    if v is False:  # jsonschema absent: minimal structural check
        return [] if _minimal_ok(name, value) else ["%s does not match the expected shape" % name]
    out = []
    for e in sorted(v.iter_errors(value), key=lambda e: list(e.path)):
        where = "/".join(str(p) for p in e.path) or "(top level)"
        out.append("%s: %s" % (where, e.message))
    return out


def _minimal_ok(name: str, value: Any) -> bool:
    if name == "answer":
        return isinstance(value, dict) and isinstance(value.get("rooms"), list)
    if name == "room":
        return (isinstance(value, dict) and isinstance(value.get("room_id"), str) and value["room_id"] != ""
                and isinstance(value.get("nodes", []), list))
    return True


def _node_ref(item: Any) -> Optional[str]:
    if isinstance(item, str):
        return item.strip()
    if isinstance(item, dict):
        v = item.get("id", item.get("node_id"))
        return v.strip() if isinstance(v, str) else None
    return None


def parse_answer_json(text: str) -> Any:
    try:
        data = extract_json(text)
    except NotJSON as e:
        raise AnswerError("the answer is not JSON (%s)" % e)
    if isinstance(data, list):
        data = {"rooms": data}
    return data


def validate_answer(text: str, ix: MapIndex, max_rooms: int, max_nodes: int,
                    allowed_rooms: Optional[List[str]] = None) -> ParsedAnswer:
    """Apply the rules above; raise :class:`AnswerError` when no room survives.  ``allowed_rooms`` (stable ids)
    restricts the rooms (stage 2)."""
    data = parse_answer_json(text)
    errs = _schema_errors("answer", ANSWER_SCHEMA, data)
    if errs:
        raise AnswerError("the JSON does not match the format {\"reasoning\": str, \"rooms\": [{\"room_id\": str, "
                          "\"nodes\": [str]}]}: " + "; ".join(errs[:3]))
    notes = []  # type: List[str]
    reasoning = data.get("reasoning", "")
    reasoning = " ".join(reasoning.split()) if isinstance(reasoning, str) else ""
    order = []  # type: List[str]
    nodes_of = {}  # type: Dict[str, List[str]]
    hallucinated = []  # type: List[str]
    bad_rooms = []  # type: List[str]

    def room_slot(sid: str) -> List[str]:
        if sid not in nodes_of:
            nodes_of[sid] = []
            order.append(sid)
        return nodes_of[sid]

    for i, item in enumerate(data["rooms"]):
        errs = _schema_errors("room", ROOM_SCHEMA, item)
        if errs:
            notes.append("rooms[%d] dropped: %s" % (i, "; ".join(errs[:2])))
            continue
        ref = item["room_id"].strip()
        a = ix.resolve_room(ref)
        if a is None:
            bad_rooms.append(ref)
            continue
        if ref != a.sid:
            notes.append("room '%s' read as %s" % (ref, a.sid))
        if allowed_rooms is not None and a.sid not in allowed_rooms:
            notes.append("room %s dropped: not among the rooms of stage 1" % a.sid)
            continue
        slot = room_slot(a.sid)
        for raw in item.get("nodes", []) or []:
            nid = _node_ref(raw)
            if not nid:
                notes.append("rooms[%d]: node entry %r dropped (not an id)" % (i, raw))
                continue
            if nid == a.sid or (nid in ix.room_by_sid and nid != a.sid):
                continue  # the room itself (or another room's id given as a node): the room entry stands
            s = ix.node_by_sid.get(nid)
            if s is None:
                hallucinated.append(nid)
                continue
            own = ix.room_of(s).sid
            if own != a.sid:
                if allowed_rooms is not None and own not in allowed_rooms:
                    notes.append("node %s dropped: its room %s is not among the chosen rooms" % (nid, own))
                    continue
                notes.append("node %s moved from %s to its room %s" % (nid, a.sid, own))
                target = room_slot(own)
            else:
                target = slot
            if any(nid in lst for lst in nodes_of.values()):
                continue
            target.append(nid)
    if hallucinated:
        notes.append("dropped node ids not in the map: %s" % ", ".join(hallucinated[:10]))
    if bad_rooms:
        notes.append("dropped room ids not in the map: %s" % ", ".join(bad_rooms[:10]))
    if not order:
        why = []
        if bad_rooms:
            why.append("room ids not in the map: %s" % ", ".join(bad_rooms[:5]))
        if hallucinated:
            why.append("node ids not in the map: %s" % ", ".join(hallucinated[:5]))
        if not data["rooms"]:
            why.append("the rooms list is empty")
        elif not why:
            why.append("no usable room entry")
        raise AnswerError("no valid room in the answer (" + "; ".join(why) + ")")
    if len(order) > max_rooms:
        notes.append("cut to %d rooms (answer had %d)" % (max_rooms, len(order)))
    rooms = []
    for sid in order[:max_rooms]:
        lst = nodes_of[sid]
        if max_nodes > 0 and len(lst) > max_nodes:
            notes.append("room %s cut to %d nodes (answer had %d)" % (sid, max_nodes, len(lst)))
        rooms.append(RoomChoice(sid, lst[:max_nodes]))
    return ParsedAnswer(rooms, reasoning, notes)


def choices_summary(p: ParsedAnswer) -> List[Tuple[str, List[str]]]:
    return [(r.room_sid, list(r.node_sids)) for r in p.rooms]
