"""Parse a free-text query into the object sought and the constraints stated in it (ROS-free, no model needed).

    parse_query("pillow in the living room on floor 0")
    -> ParsedQuery(object="pillow", level_text="0", room_phrase="living room", ...)

Recognised floor/level phrases (case-insensitive; removed from the object text): ``on floor 2``, ``level -1``,
``on the 2nd floor``, ``second floor``, ``ground floor`` (-> "0"), ``basement`` (-> the lowest level < 0),
``2F`` / ``F2`` / ``B1`` (-> "-1"), ``upstairs`` / ``downstairs`` (-> "up" / "down": relative to the robot's level),
``top floor`` (-> "top").  :mod:`.floors` matches them to the levels of the map that hold rooms; a floor the map does
not have is a note and is ignored.

Purpose phrasings ("I want to toast some bread", "where can I wash my hands?") become an object and room types
(:mod:`.purpose`, the table ``config/retrieval_purposes.json``).

Room phrases: the text after ``in / inside / within / at / from / near / by [the|a|an|my|our]``.  Whether it names a
room is decided by the caller (:class:`~osmag_llm.retrieval.backends.offline_embedding.OfflineRetriever` matches it
against room names and types); if it does not, it stays part of the object text ("heat my lunch in a microwave").
With exactly one candidate, ``object`` is given without it (``object_full`` keeps it, for the caller to restore when
the phrase names no room); with several the caller decides.
"""
import re
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

from .purpose import Purpose, parse_purpose

MAX_QUERY_CHARS = 500

ORDINALS = {"first": "1", "second": "2", "third": "3", "fourth": "4", "fifth": "5", "sixth": "6", "seventh": "7",
            "eighth": "8", "ninth": "9", "tenth": "10"}
_FLOORWORD = r"(?:floor|level|storey|story|flr|fl)"
_LEVEL_PATTERNS = [
    # "on floor 2", "level -1", "floor no. 3"
    (re.compile(r"\b(?:(?:on|at|in|from)\s+)?(?:the\s+)?" + _FLOORWORD + r"\.?\s*(?:no\.?\s*|number\s*|#\s*)?"
                r"(-?\d+(?:\.\d+)?)(?![\w.])", re.I), "num"),
    # "on the 2nd floor"
    (re.compile(r"\b(?:(?:on|at|in|from)\s+)?(?:the\s+)?(-?\d+)(?:st|nd|rd|th)\s+" + _FLOORWORD + r"\b", re.I),
     "num"),
    # "on the second floor"
    (re.compile(r"\b(?:(?:on|at|in|from)\s+)?(?:the\s+)?(" + "|".join(ORDINALS) + r")\s+" + _FLOORWORD + r"\b",
                re.I), "ord"),
    (re.compile(r"\b(?:(?:on|at|in|from)\s+)?(?:the\s+)?(ground)\s+" + _FLOORWORD + r"\b", re.I), "ground"),
    (re.compile(r"\b(?:(?:on|at|in|from)\s+)?(?:the\s+)?(basement)\b", re.I), "basement"),
    (re.compile(r"\b(?:(?:on|at|in|from)\s+)?(?:the\s+)?(top)\s+" + _FLOORWORD + r"\b", re.I), "top"),
    (re.compile(r"\b(upstairs|downstairs)\b", re.I), "updown"),
    # "2F", "F2" (as written in Chinese / Japanese buildings), "B1"
    (re.compile(r"(?<![\w-])(?:on\s+)?(\d+)\s?f(?![\w])", re.I), "num"),
    (re.compile(r"(?<![\w-])(?:on\s+)?f(\d+)(?![\w])", re.I), "num"),
    (re.compile(r"(?<![\w-])(?:on\s+)?b(\d+)(?![\w])", re.I), "neg"),
]
_ROOM_PREP = re.compile(r"\b(in|inside|within|at|from|near|by|of)\s+(?:(?:the|a|an|my|our|some)\s+)?", re.I)
_FILLERS = [
    r"please", r"can you", r"could you", r"would you", r"help me",
    r"where can i find", r"where could i find", r"where do i find", r"where would i find", r"where might i find",
    r"where can i get", r"where is", r"where's", r"where are", r"where", r"is there", r"are there",
    r"i need to find", r"i need", r"i want", r"i'm looking for", r"i am looking for", r"looking for",
    r"find me", r"find", r"locate", r"search for", r"look for", r"bring me", r"bring", r"fetch", r"get me", r"get",
    r"show me", r"go to", r"navigate to", r"take me to",
]
_LEAD = re.compile(r"^(?:(?:" + "|".join(_FILLERS) + r")\b[\s,]*)+", re.I)
_ARTICLE = re.compile(r"^(?:(?:the|a|an|some|my|our|any|one)\s+)+", re.I)
_TRAIL = re.compile(r"[\s?.!,;:]+$|\s+(?:please|for me|now)$|\s+(?:that|which)\s+(?:is|are)(?:\s+located)?$", re.I)
# "go to the kitchen and find the kettle" -> "the kettle in the kitchen"
_GO_AND = re.compile(r"^(?:please\s+)?(?:go|head|walk|drive|move)\s+(?:to|into|over\s+to)\s+(?P<room>.+?)\s+and\s+"
                     r"(?:find|get|fetch|bring|look\s+for|search\s+for|grab|pick\s+up|locate)(?:\s+me)?\s+(?P<obj>.+)$",
                     re.I)


class BadQuery(ValueError):
    """An empty, over-long or otherwise unusable query."""


@dataclass
class ParsedQuery:
    text: str                                   # the query as given (whitespace-normalised)
    object: str                                 # what is sought, fillers and constraints removed
    level_text: Optional[str] = None            # the level as stated ("2", "-1"), before matching the map
    level_kind: str = ""                        # num | ord | ground | basement | neg
    level_span: Optional[Tuple[int, int]] = None
    room_phrase: str = ""                       # candidate room phrase (the caller decides whether it is a room)
    room_span: Optional[Tuple[int, int]] = None
    candidates: List[Tuple[int, str]] = field(default_factory=list)  # (start, phrase) of every "in ..." tail
    object_full: str = ""                       # the object text with any room phrase kept
    purpose: Optional[Purpose] = None           # the activity of a purpose phrasing ("toast some bread")
    types: List[str] = field(default_factory=list)   # room types implied by the purpose (soft prior)

    def object_without_room(self) -> str:
        """Object text once the room phrase is accepted as a room."""
        return _object_of(self._strip(self.room_span))[0] if self.room_span else self.object

    def _strip(self, span: Optional[Tuple[int, int]]) -> str:
        t = self._no_level
        if span:
            t = t[:span[0]] + " " + t[span[1]:]
        return t

    _no_level = ""


def _clean_object(t: str) -> str:
    t = " ".join(t.split())
    for _ in range(3):
        t = _TRAIL.sub("", t).strip()
        t = _LEAD.sub("", t).strip()
        t = _ARTICLE.sub("", t).strip()
    return t


def _object_of(t: str) -> Tuple[str, Optional[Purpose]]:
    """The object of a text (purpose phrasings through the table, else fillers removed)."""
    pp = parse_purpose(" ".join(t.split()))
    if pp is not None:
        return pp.object, pp
    return _clean_object(t), None


def normalise(query: str) -> str:
    if query is None:
        raise BadQuery("the query is empty")
    if not isinstance(query, str):
        raise BadQuery("the query must be text, got %s" % type(query).__name__)
    q = " ".join(query.replace("\x00", " ").split())
    if not q:
        raise BadQuery("the query is empty")
    try:
        q.encode("utf-8")
    except UnicodeEncodeError as e:     # a lone surrogate: bytes that were not UTF-8 (a shell argument), or "\ud800"
        raise BadQuery("the query is not valid text: character %d is %r (not UTF-8)" % (e.start, q[e.start]))
    if len(q) > MAX_QUERY_CHARS:
        raise BadQuery("the query is %d characters long (limit %d)" % (len(q), MAX_QUERY_CHARS))
    if not re.search(r"\w", q):
        raise BadQuery("the query '%s' holds no words" % q)
    return q


def parse_query(query: str) -> ParsedQuery:
    q = normalise(query)
    level_text = None
    level_kind = ""
    level_span = None
    rest = q
    for rx, kind in _LEVEL_PATTERNS:
        mo = rx.search(rest)
        if not mo:
            continue
        g = mo.group(1).lower()
        if kind == "ord":
            level_text = ORDINALS[g]
        elif kind == "ground":
            level_text = "0"
        elif kind == "basement":
            level_text = "basement"
        elif kind == "top":
            level_text = "top"
        elif kind == "updown":
            level_text = "up" if g == "upstairs" else "down"
        elif kind == "neg":
            level_text = "-" + str(int(g))
        else:
            level_text = g
        level_kind = kind
        level_span = (mo.start(), mo.end())
        rest = rest[:mo.start()] + " " + rest[mo.end():]
        break
    rest_n = " ".join(rest.split())
    mo = _GO_AND.match(rest_n)
    if mo:
        rest_n = "%s in %s" % (mo.group("obj").strip(), mo.group("room").strip())
    cands = []  # type: List[Tuple[int, str]]
    for mo in _ROOM_PREP.finditer(rest_n):
        tail = _TRAIL.sub("", rest_n[mo.end():]).strip()
        if tail:
            cands.append((mo.start(), tail))
    full, pp = _object_of(rest_n)
    full = full or _clean_object(q) or q
    obj = full
    if len(cands) == 1:
        without, pp1 = _object_of(rest_n[:cands[0][0]])
        if without:
            obj, pp = without, pp1 or pp
    pq = ParsedQuery(text=q, object=obj, level_text=level_text, level_kind=level_kind, level_span=level_span,
                     candidates=cands, object_full=full, purpose=pp, types=list(pp.types) if pp else [])
    pq._no_level = rest_n
    return pq


def accept_room(pq: ParsedQuery, start: int, phrase: str) -> None:
    """Record that the tail starting at ``start`` names a room: it leaves the object text."""
    pq.room_phrase = phrase
    pq.room_span = (start, len(pq._no_level))
    obj, pp = _object_of(pq._strip(pq.room_span))
    if obj:
        pq.object = obj
        if pp is not None:
            pq.purpose, pq.types = pp, list(pp.types)


def reject_rooms(pq: ParsedQuery) -> None:
    """No candidate names a room: the object text keeps the phrase ("heat my lunch in a microwave")."""
    if pq.object_full and pq.room_span is None:
        pq.object = pq.object_full
