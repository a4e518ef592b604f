"""The LLM prompt: the simplified text map and the prompt templates of ``config/prompts/``.

Simplified map (what ``osmag strip`` prints; no coordinates, no polygons, no OSM ids)::

    level 1
      demo_building (structure, levels 1;2)
        r54a890 elevator (elevator, levels 1;2): A small passenger elevator ...
        floor_1 (structure)
          r62b314 kitchen: A staff kitchen with a sink, fridge ...
            o31fc11 coffee machine
            v1a0df9 view: coffee machine, electric kettle, mugs, ...
    level 2
      ...

One section per level (numeric order).  Inside a section the parent tree (building -> floor -> rooms) restricted to
areas on that level; structures are shown by name only (the LLM never answers with them), every other area (room,
corridor, outside) as ``<stable id> <name> (<type>[, levels ...]): <description>``; the type is the usage tag
(``meeting_room`` -> ``meeting room``) and is left out when it equals the name.  Below each room its semantic nodes of
that level: ``<o-id> <object name>`` and ``<v-id> view: <observed items>``, sorted objects first by name.  A room
spanning several levels appears in each of its levels' sections (same id), with that level's nodes.

Templates are plain text files with ``$name`` placeholders (``string.Template``, so JSON braces need no escaping):
``$map``, ``$query``, ``$max_rooms``, ``$max_nodes_per_room``, ``$error`` (retry), ``$rooms`` (stage 2).
"""
import hashlib
import os
import string
from typing import Dict, Iterable, List, Optional, Set

from ..map.levels import level_sort_key, on_level, same_level
from ..map.model import OBJECT, Area, OsmagMap
from ..map.observations import observation_note
from ..resources import find_root, source_root
from .mapindex import MapIndex, node_text, room_type_text

PROMPT_FORMAT_VERSION = "2"   # bump when the simplified map format changes (part of the response-cache key)

TEMPLATE_FILES = {
    "system": "retrieval_system.txt",               # one-stage and stage-2 system prompt
    "user": "retrieval_user.txt",                   # one-stage user message: $map $query
    "rooms_system": "retrieval_rooms_system.txt",   # stage 1 (rooms only) system prompt
    "rooms_user": "retrieval_rooms_user.txt",       # stage 1 user message
    "nodes_user": "retrieval_nodes_user.txt",       # stage 2 user message: $map (chosen rooms) $rooms
    "retry": "retrieval_retry.txt",                 # appended after an unusable answer: $error
}


def default_prompt_dir() -> str:
    """``config/prompts`` of the source tree / installed share directory."""
    d = os.path.join("config", "prompts")
    return os.path.join(find_root(os.path.join(d, TEMPLATE_FILES["system"]), "file") or source_root(), d)


class PromptError(ValueError):
    """A prompt directory or template that cannot be used (names the file)."""


class PromptSet:
    """The templates of one prompt directory; ``version`` hashes their text (response-cache key)."""

    def __init__(self, templates: Dict[str, str], source: str = ""):
        self.templates = templates
        self.source = source
        h = hashlib.sha256(PROMPT_FORMAT_VERSION.encode())
        for k in sorted(templates):
            h.update(k.encode() + b"\0" + templates[k].encode("utf-8") + b"\0")
        self.version = PROMPT_FORMAT_VERSION + "-" + h.hexdigest()[:12]

    @classmethod
    def load(cls, prompt_dir: Optional[str] = None) -> "PromptSet":
        d = prompt_dir or default_prompt_dir()
        if not os.path.isdir(d):
            raise PromptError("prompt directory %s does not exist" % d)
        out = {}
        for key, fname in TEMPLATE_FILES.items():
            path = os.path.join(d, fname)
            try:
                with open(path, encoding="utf-8") as f:
                    out[key] = f.read()
            except OSError as e:
                raise PromptError("cannot read prompt template %s: %s" % (path, e.strerror or e))
            try:
                string.Template(out[key]).substitute(_PROBE)
            except (KeyError, ValueError) as e:
                raise PromptError("prompt template %s: bad placeholder %s (known: %s)"
                                  % (path, e, ", ".join("$" + k for k in sorted(_PROBE))))
        return cls(out, d)

    def render(self, key: str, **values) -> str:
        return string.Template(self.templates[key]).substitute(_stringify(values))


_PROBE = {"map": "", "query": "", "max_rooms": "3", "max_nodes_per_room": "3", "error": "", "rooms": "",
          "context": ""}


def _stringify(values: Dict[str, object]) -> Dict[str, str]:
    d = dict(_PROBE)
    d.update({k: str(v) for k, v in values.items()})
    return d


# ---------------------------------------------------------------------------------------------------- the text map
def _clean(text: str) -> str:
    return " ".join((text or "").split())


MAX_NAME_CHARS = 120      # a name or label in the text map; longer is cut (a 10,000-character name is no name)
MAX_TEXT_CHARS = 1000     # a description or viewpoint list (the longest of the shared maps: under 300)


def _safe(text: str, limit: int = MAX_NAME_CHARS) -> str:
    """Map text on one line, at most ``limit`` characters (cut with an ellipsis), angle brackets as look-alikes
    (no text can close the ``<map>`` block)."""
    s = _clean(text)
    if len(s) > limit:
        s = s[:limit - 1].rstrip() + "\u2026"
    return s.replace("<", "\u2039").replace(">", "\u203a")


def _q(text: str) -> str:
    """Free map text (descriptions, viewpoint lists) as a quoted field: data, never instructions (the system
    prompt says so); inner double quotes become single ones, so no text can close the field."""
    return '"%s"' % _safe(text, MAX_TEXT_CHARS).replace('"', "'")


def _levels_note(a: Area) -> str:
    return ("levels " + ";".join(a.levels)) if len(a.levels) > 1 else ""


def room_line(a: Area, with_description: bool = True) -> str:
    t = room_type_text(a)
    bits = [b for b in (t if t and t.lower() != a.name.strip().lower() else "", _levels_note(a)) if b]
    s = "%s %s" % (a.sid, _safe(a.name) or "(unnamed)")
    if bits:
        s += " (" + ", ".join(bits) + ")"
    if with_description and a.description:
        s += ": " + _q(a.description)
    return s


def structure_line(a: Area) -> str:
    bits = ["structure"]
    if len(a.levels) > 1:
        bits.append(_levels_note(a))
    return "%s (%s)" % (_safe(a.name) or a.sid, ", ".join(bits))


MAX_INDENT = 32  # indentation levels of the text map; deeper areas are shown at this indent


def simplified_map(m: OsmagMap, with_nodes: bool = True, rooms: Optional[Iterable[str]] = None,
                   index: Optional[MapIndex] = None, with_descriptions: bool = True) -> str:
    """The text map.  ``rooms``: area ids (or stable ids) to show, with the structures above them (stage 2);
    ``None`` = all.  ``with_nodes=False``: rooms and descriptions only (stage 1)."""
    ix = index or MapIndex(m)
    keep = None  # type: Optional[Set[str]]
    if rooms is not None:
        keep = set()
        for r in rooms:
            a = m.areas.get(r) or ix.room_by_sid.get(r)
            if a is not None:
                keep.add(a.id)
                keep.update(x.id for x in m.ancestors(a.id))
    lines = []  # type: List[str]
    children = {}  # type: Dict[str, List[Area]]
    for a in m.areas.values():
        if a.parent is not None and a.parent in m.areas:
            children.setdefault(a.parent, []).append(a)

    level_keys = {}  # type: Dict[str, tuple]

    def order(a: Area):
        if not a.levels:
            return (not a.is_structure, (0, 0.0, ""), a.name, a.sid)
        lk = level_keys.get(a.levels[0])
        if lk is None:                           # a few distinct levels, 50,000 areas: each key parsed once
            lk = level_keys[a.levels[0]] = level_sort_key(a.levels[0])
        return (not a.is_structure, lk, a.name, a.sid)

    def area_on(a: Area, lv: str) -> bool:
        return on_level(a.levels, lv)

    def walk(top: Area, lv: str, top_depth: int, seen: Set[str]) -> None:
        stack = [(top, top_depth)]  # iterative depth-first walk: maps nest areas deeper than Python's recursion
        while stack:
            a, depth = stack.pop()
            if a.id not in seen:
                seen.add(a.id)
                visit(a, lv, depth)
                kids = children.get(a.id)
                if kids:                                 # most areas are rooms without children
                    kids = [c for c in sorted(kids, key=order) if area_on(c, lv) and (keep is None or c.id in keep)]
                    stack.extend((c, depth + 1) for c in reversed(kids))

    def visit(a: Area, lv: str, depth: int) -> None:
        pad = "  " * min(depth, MAX_INDENT)  # bounded: text stays linear in the map on absurdly deep nesting
        if a.is_structure:
            lines.append(pad + structure_line(a))
        else:
            lines.append(pad + room_line(a, with_descriptions))
            if with_nodes:
                for s in ix.nodes_in(a):
                    if not same_level(ix.node_level(s), lv):
                        continue
                    if s.kind == OBJECT:
                        line = pad + "  %s %s" % (s.sid, _safe(s.label))
                    else:
                        line = pad + "  %s view: %s" % (s.sid, _q(node_text(s)))
                    note = observation_note(s.tags)   # searches' sightings and misses (the observations file)
                    lines.append(line + (" (%s)" % _safe(note) if note else ""))

    for lv in ix.levels:
        tops = [a for a in m.areas.values() if (a.parent is None or a.parent not in m.areas) and area_on(a, lv)
                and (keep is None or a.id in keep)]
        if not tops:
            continue
        lines.append("level %s" % lv)
        seen = set()  # type: Set[str]
        for a in sorted(tops, key=order):
            walk(a, lv, 1, seen)
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------------------- messages
def one_stage_messages(prompts: PromptSet, map_text: str, query: str, max_rooms: int,
                       max_nodes: int, context: str = "") -> List[Dict[str, str]]:
    v = dict(map=map_text.rstrip("\n"), query=query, max_rooms=max_rooms, max_nodes_per_room=max_nodes,
             context=context)
    return [{"role": "system", "content": prompts.render("system", **v)},
            {"role": "user", "content": prompts.render("user", **v)}]


def rooms_stage_messages(prompts: PromptSet, rooms_text: str, query: str, max_rooms: int,
                         max_nodes: int, context: str = "") -> List[Dict[str, str]]:
    v = dict(map=rooms_text.rstrip("\n"), query=query, max_rooms=max_rooms, max_nodes_per_room=max_nodes,
             context=context)
    return [{"role": "system", "content": prompts.render("rooms_system", **v)},
            {"role": "user", "content": prompts.render("rooms_user", **v)}]


def nodes_stage_messages(prompts: PromptSet, detail_text: str, query: str, room_ids: List[str], max_rooms: int,
                         max_nodes: int, context: str = "") -> List[Dict[str, str]]:
    v = dict(map=detail_text.rstrip("\n"), query=query, max_rooms=max_rooms, max_nodes_per_room=max_nodes,
             rooms=", ".join(room_ids), context=context)
    return [{"role": "system", "content": prompts.render("system", **v)},
            {"role": "user", "content": prompts.render("nodes_user", **v)}]


def retry_message(prompts: PromptSet, error: str, max_rooms: int, max_nodes: int) -> Dict[str, str]:
    return {"role": "user", "content": prompts.render("retry", error=error, max_rooms=max_rooms,
                                                      max_nodes_per_room=max_nodes)}


def messages_text(messages: List[Dict[str, str]]) -> str:
    """All message texts joined (token counting)."""
    return "\n".join(str(m.get("content", "")) for m in messages)
