"""The simplified text map an LLM sees: hierarchy, rooms and semantic nodes with stable ids; no coordinates.

Placeholder format owned by the foundation; the retrieval part (``osmag_llm.retrieval``) builds its prompts on it.
"""
from typing import List

from .map.levels import level_sort_key
from .map.model import OBJECT, Area, OsmagMap


def _room_line(a: Area) -> str:
    kind = a.usage or a.area_type or "area"
    s = "%s [%s] %s" % (a.sid, kind, a.name or "(unnamed)")
    if a.description:
        s += " — " + a.description
    return s


def simplified_map_text(m: OsmagMap, with_nodes: bool = True) -> str:
    lines = []  # type: List[str]

    def walk(a: Area, depth: int) -> None:
        lines.append("  " * depth + _room_line(a))
        if with_nodes:
            for s in sorted(m.semantic_in(a.id), key=lambda s: (s.kind, s.label, s.sid)):
                if s.kind == OBJECT:
                    lines.append("  " * (depth + 1) + "%s object: %s" % (s.sid, s.label))
                else:
                    lines.append("  " * (depth + 1) + "%s view: %s" % (s.sid, ", ".join(s.observed)))
        for c in sorted(m.children(a.id), key=lambda c: (level_sort_key(c.levels[0]), c.name, c.sid)):
            walk(c, depth + 1)

    for level in m.levels():
        tops = [a for a in m.top_areas() if a.levels[0] == level]
        if not tops:
            continue
        lines.append("level %s:" % level)
        for a in sorted(tops, key=lambda a: (not a.is_structure, a.name, a.sid)):
            walk(a, 1)
    return "\n".join(lines) + "\n"
