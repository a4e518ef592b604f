"""What the ``search_monitor`` node shows, ROS-free: text items for the query, the retrieval answer (rooms and
nodes, ranked, with names), the LLM's reasoning, the current step of the search, and labels at the map's nodes.

Inputs are plain dicts (the node converts messages): the goal (``query``, ``object``), the retrieval answer (the
JSON of ``RetrievalResult.to_dict()``, published by ``retrieval_server`` on ``~last_answer``), the FindObject
feedback and result fields.  :meth:`SearchPanel.items` returns :class:`TextItem` s in map coordinates; one
namespace per kind (``query``, ``step``, ``answer``, ``reasoning``, ``answer_labels``, ``node_labels``) so each can
be toggled in rviz.  The panel sits above the map's bounding box, lines in fixed slots (docs/monitoring.md).
"""
import re
from typing import Dict, List, Optional, Tuple

from .text import escape, shorten, shorten_list, wrap

LABEL_MODES = ('current_room', 'all', 'none')
NAMESPACES = ('query', 'step', 'answer', 'reasoning', 'answer_labels', 'node_labels')

# slots of the panel, top to bottom
SLOT_QUERY = 0
SLOT_STEP = 1          # two lines: the step, the executive's message
SLOT_ANSWER = 3        # one line per answered room (max_rooms)


class PanelError(ValueError):
    pass


class TextItem(object):
    """One text marker: namespace, id, position (map frame, m), height (m, the marker's scale.z), scheme colour."""
    __slots__ = ('ns', 'id', 'x', 'y', 'z', 'size', 'color', 'text')

    def __init__(self, ns, mid, x, y, z, size, color, text):
        self.ns, self.id, self.x, self.y, self.z = ns, int(mid), float(x), float(y), float(z)
        self.size, self.color, self.text = float(size), color, text

    def __repr__(self):
        return 'TextItem(%s/%d %r)' % (self.ns, self.id, self.text)


class PanelConfig(object):
    """Layout parameters (the node's ~parameters of the same names; docs/monitoring.md)."""

    def __init__(self, text_size=0.36, label_size=0.32, line_spacing=1.4, width_chars=95, max_rooms=3,
                 reasoning_chars=420, reasoning_lines=3, labels='current_room', label_chars=28,
                 viewpoint_items=3, margin=0.8, panel_xy=None):
        self.text_size = float(text_size)
        self.label_size = float(label_size)
        self.line_spacing = float(line_spacing)
        self.width_chars = int(width_chars)
        self.max_rooms = int(max_rooms)
        self.reasoning_chars = int(reasoning_chars)
        self.reasoning_lines = int(reasoning_lines)
        self.labels = str(labels)
        self.label_chars = int(label_chars)
        self.viewpoint_items = int(viewpoint_items)
        self.margin = float(margin)
        self.panel_xy = None if panel_xy in (None, '', []) else (float(panel_xy[0]), float(panel_xy[1]))
        self.validate()

    def validate(self):
        if self.labels not in LABEL_MODES:
            raise PanelError('~labels %r: must be one of %s' % (self.labels, '|'.join(LABEL_MODES)))
        for name in ('text_size', 'label_size', 'line_spacing'):
            v = getattr(self, name)
            if not 0.0 < v < 10.0:
                raise PanelError('~%s %r: must be in (0, 10)' % (name, v))
        for name, lo in (('width_chars', 20), ('max_rooms', 1), ('reasoning_chars', 10), ('reasoning_lines', 0),
                         ('label_chars', 4), ('viewpoint_items', 1)):
            if getattr(self, name) < lo:
                raise PanelError('~%s %r: must be >= %d' % (name, getattr(self, name), lo))

    @property
    def slots(self) -> int:
        return SLOT_ANSWER + self.max_rooms + self.reasoning_lines


class MapNode(object):
    __slots__ = ('sid', 'kind', 'label', 'x', 'y', 'z', 'room', 'level')

    def __init__(self, sid, kind, label, x, y, z, room, level):
        self.sid, self.kind, self.label = sid, kind, label
        self.x, self.y, self.z, self.room, self.level = x, y, z, room, level


class MapInfo(object):
    """What the panel needs of the map: its bounding box, semantic nodes (by stable id) and room names."""

    def __init__(self, bbox, nodes, room_names):
        self.bbox = tuple(float(v) for v in bbox)   # xmin, ymin, xmax, ymax
        self.nodes = nodes                           # sid -> MapNode (room = the room's stable id)
        self.room_names = room_names                 # room sid -> name

    @classmethod
    def from_map(cls, m) -> 'MapInfo':
        """From an :class:`osmag_llm.map.OsmagMap`."""
        sid_of = dict((a.id, a.sid) for a in m.areas.values())
        names = dict((a.sid, a.name or a.sid) for a in m.areas.values())
        nodes = {}
        for s in m.semantic_nodes.values():
            nodes[s.sid] = MapNode(s.sid, s.kind, s.label, s.x, s.y, s.z if s.z is not None else 0.5,
                                   sid_of.get(s.room, ''), s.level)
        return cls(m.bbox(), nodes, names)


def node_text(kind: str, label: str, chars: int, items: int) -> str:
    """A node's label as shown: objects by name, viewpoints by their first ``items`` observed objects."""
    if kind == 'viewpoint':
        return shorten(shorten_list(label, items, item_chars=max(4, chars // 2)), chars)
    return shorten(label, chars)


_VISIT = re.compile(r'^(?:r\d+ )?#(\d+) (\S+) .*: ([a-z_]+)(?: - .*)?$')   # [r<round> ]#rank id ...: status


def visit_statuses(lines) -> Dict[str, str]:
    """node id -> status from FindObject result ``visits`` lines ("r1 #2 o12 object (Kitchen) kettle: found")."""
    out = {}
    for ln in lines or []:
        m = _VISIT.match(str(ln))
        if m:
            out[m.group(2)] = m.group(3)
    return out


CHAR_WIDTH = 0.5       # rviz text: a character's width / the text height (measured on screenshots: ~0.45)
OFFSETS = (0, 1, -1, 2, -2, 3, -3)


def label_box(t: TextItem, dy: float = 0.0) -> Tuple[float, float, float, float]:
    """Estimated (xmin, ymin, xmax, ymax) of a text item shown top-down (rviz centres text on its position)."""
    half_w = 0.5 * CHAR_WIDTH * t.size * max(1, len(t.text))
    half_h = 0.6 * t.size
    return (t.x - half_w, t.y + dy - half_h, t.x + half_w, t.y + dy + half_h)


def _overlap(a, b) -> float:
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return w * h if w > 0 and h > 0 else 0.0


def place_labels(labels: List[TextItem], keep=lambda t: False, blocked=()) -> List[TextItem]:
    """Labels that do not overlap: each is moved up or down by up to 3 line heights to a free spot, in order;
    a label with no free spot is left out, unless ``keep(label)`` (then it takes the least-covered spot).
    ``blocked``: boxes no label may cover (the panel)."""
    placed = list(blocked)  # type: List[Tuple[float, float, float, float]]
    out = []
    for t in labels:
        step = 1.2 * t.size
        best, best_cover = None, None
        for k in OFFSETS:
            box = label_box(t, k * step)
            cover = sum(_overlap(box, p) for p in placed)
            if best_cover is None or cover < best_cover - 1e-12:
                best, best_cover = (k * step, box), cover
            if cover == 0.0:
                break
        if best_cover and not keep(t):
            continue
        t.y += best[0]
        placed.append(best[1])
        out.append(t)
    return out


class SearchPanel(object):
    """The monitor's state: feed it goals, answers, feedback and results; read :meth:`items`."""

    def __init__(self, info: MapInfo, cfg: Optional[PanelConfig] = None):
        self.info = info
        self.cfg = cfg or PanelConfig()
        self.goal = None        # type: Optional[dict]
        self.answer = None      # type: Optional[dict]
        self.feedback = None    # type: Optional[dict]
        self.result = None      # type: Optional[dict]
        self.level = ''

    # ---------------------------------------------------------------- inputs
    def on_goal(self, query: str, obj: str = '') -> None:
        self.goal = {'query': query, 'object': obj}
        self.answer = self.feedback = self.result = None

    def on_answer(self, answer: dict) -> None:
        if not isinstance(answer, dict) or not isinstance(answer.get('nodes', []), list):
            raise PanelError('retrieval answer: not a JSON object with a "nodes" list')
        self.answer = answer

    def on_feedback(self, fb: dict) -> None:
        self.feedback = fb
        if fb.get('level'):
            self.level = str(fb['level'])

    def on_result(self, res: dict) -> None:
        self.result = res

    def on_level(self, level: str) -> None:
        self.level = str(level)

    # ---------------------------------------------------------------- layout
    def anchor(self) -> Tuple[float, float]:
        """(x of the line centres, y of the top line)."""
        if self.cfg.panel_xy is not None:
            return self.cfg.panel_xy
        xmin, _, xmax, ymax = self.info.bbox[0], self.info.bbox[1], self.info.bbox[2], self.info.bbox[3]
        step = self.cfg.text_size * self.cfg.line_spacing
        return (0.5 * (xmin + xmax), ymax + self.cfg.margin + (self.cfg.slots - 1) * step)

    def panel_box(self) -> Tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) the panel's lines may take."""
        x, y0 = self.anchor()
        step = self.cfg.text_size * self.cfg.line_spacing
        half_w = 0.5 * CHAR_WIDTH * self.cfg.text_size * self.cfg.width_chars
        return (x - half_w, y0 - (self.cfg.slots - 1) * step - 0.6 * self.cfg.text_size, x + half_w,
                y0 + 0.6 * self.cfg.text_size)

    def _line(self, ns, slot, mid, color, text) -> TextItem:
        x, y0 = self.anchor()
        step = self.cfg.text_size * self.cfg.line_spacing
        return TextItem(ns, mid, x, y0 - slot * step, 2.0, self.cfg.text_size, color, text)

    # ---------------------------------------------------------------- items
    def items(self) -> List[TextItem]:
        out = []  # type: List[TextItem]
        w = self.cfg.width_chars
        if self.goal is None:
            out.append(self._line('query', SLOT_QUERY, 0, 'text', 'search monitor: waiting for a find_object goal'))
        else:
            q = 'query: "%s"' % shorten(self.goal['query'], w - 20)
            if self.goal.get('object'):
                q += '  (object: %s)' % shorten(self.goal['object'], 30)
            out.append(self._line('query', SLOT_QUERY, 0, 'text', shorten(q, w)))
        for i, (color, text) in enumerate(self._step_lines()):
            out.append(self._line('step', SLOT_STEP + i, i, color, shorten(text, w)))
        rooms = self._answer_rooms()
        for i, text in enumerate(rooms[:self.cfg.max_rooms]):
            out.append(self._line('answer', SLOT_ANSWER + i, i, 'answer_%d' % (min(i, 2) + 1), shorten(text, w)))
        if self.answer is not None and self.cfg.reasoning_lines > 0:
            r = shorten(self.answer.get('reasoning', '') or '(no reasoning given)', self.cfg.reasoning_chars)
            backend = shorten(str(self.answer.get('backend', '') or '?'), 30)
            lines = wrap('reasoning (%s): %s' % (backend, r), w, self.cfg.reasoning_lines)
            for i, text in enumerate(lines):
                out.append(self._line('reasoning', SLOT_ANSWER + self.cfg.max_rooms + i, i, 'reasoning', text))
        labels = self._answer_labels()
        labels += self._node_labels(set(str(n.get('node_id', '')) for n in self._answer_nodes()))
        out.extend(place_labels(labels, keep=lambda t: t.ns == 'answer_labels', blocked=[self.panel_box()]))
        return out

    def _step_lines(self) -> List[Tuple[str, str]]:
        r, fb = self.result, self.feedback
        if r is not None:
            name = r.get('outcome_name') or str(r.get('outcome', '?'))
            head = 'done: %s' % name
            if r.get('found'):
                node = r.get('node') or {}
                head += ' - %s at #%s %s in %s' % (shorten(r.get('object', '') or 'object', 30), node.get('rank', '?'),
                                                  node.get('node_id', '?'), shorten(node.get('room_name', '?'), 30))
            head += ' (%d/%d nodes, %.1f m, %.0f s)' % (
                int(r.get('nodes_visited', 0)), int(r.get('nodes_total', 0)), float(r.get('path_length_m', 0.0)),
                float(r.get('elapsed_s', 0.0)))
            return [('found' if r.get('found') else 'failed', head), ('text', escape(r.get('message', '')))]
        if fb is None:
            return [] if self.goal is None else [('step', 'step: starting')]
        state = str(fb.get('state', '') or '?')
        head = 'step: %s' % state
        if int(fb.get('rank', 0) or 0) > 0:
            head += ' #%d/%d %s %s in %s' % (int(fb['rank']), int(fb.get('nodes_total', 0)), fb.get('node_id', ''),
                                             node_text(fb.get('node_kind', ''), fb.get('node_label', ''), 30, 2),
                                             shorten(fb.get('room_name', '') or fb.get('room_id', ''), 30))
        extra = []
        if fb.get('level'):
            extra.append('level %s' % fb['level'])
        if int(fb.get('round', 0) or 0) > 1:
            extra.append('round %d' % int(fb['round']))
        extra.append('%d visited' % int(fb.get('nodes_visited', 0)))
        extra.append('%.0f s' % float(fb.get('elapsed_s', 0.0)))
        head += ' (%s)' % ', '.join(extra)
        return [('step', head), ('text', escape(fb.get('message', '')))]

    def _answer_nodes(self) -> List[dict]:
        if self.answer is None:
            return []
        return [n for n in self.answer.get('nodes', []) if isinstance(n, dict)]

    def _answer_rooms(self) -> List[str]:
        if self.answer is None:
            return []
        nodes = self._answer_nodes()
        if not nodes:
            return ['answer: none (%s: %s)' % (self.answer.get('outcome_name', '?'),
                                               shorten(self.answer.get('message', ''), 60))]
        order, by_room = [], {}
        for n in nodes:
            rid = str(n.get('room_id', ''))
            if rid not in by_room:
                order.append(rid)
                by_room[rid] = []
            by_room[rid].append(n)
        out = []
        for i, rid in enumerate(order):
            ns = by_room[rid]
            name = shorten(ns[0].get('room_name', '') or rid, 30)
            parts = ['#%s %s %s' % (n.get('rank', '?'), n.get('node_id', ''),
                                    node_text(n.get('kind', ''), n.get('label', ''), 24, 2))
                     for n in ns if n.get('kind') != 'room']
            out.append('%d. %s [%s]%s' % (i + 1, name, rid, (': ' + ', '.join(parts)) if parts else ''))
        return out

    def _current_status(self) -> Tuple[str, Dict[str, str]]:
        fb = self.feedback if self.result is None else None
        current = str(fb.get('node_id', '')) if fb else ''
        statuses = visit_statuses(self.result.get('visits', [])) if self.result else {}
        return current, statuses

    def _answer_labels(self) -> List[TextItem]:
        from .colors import STATUS
        current, statuses = self._current_status()
        out = []
        for i, n in enumerate(self._answer_nodes()):
            nid = str(n.get('node_id', ''))
            text = '#%s %s %s' % (n.get('rank', i + 1), nid,
                                  node_text(n.get('kind', ''), n.get('label', ''), self.cfg.label_chars,
                                            self.cfg.viewpoint_items))
            color = 'label'
            if nid == current:
                text, color = '>> ' + text, 'label_current'
            elif statuses.get(nid, 'pending') != 'pending':
                st = statuses[nid]
                text += ' (%s)' % st.replace('_', ' ')
                color = 'label_found' if STATUS.get(st) == 'found' else 'label'
            y = float(n.get('y', 0.0)) + 0.3 + self.cfg.label_size
            out.append(TextItem('answer_labels', i, n.get('x', 0.0), y, 2.5, self.cfg.label_size, color, text))
        return out

    def _node_labels(self, skip) -> List[TextItem]:
        mode = self.cfg.labels
        if mode == 'none':
            return []
        if mode == 'current_room':
            fb = self.feedback if self.result is None else None
            room = str(fb.get('room_id', '')) if fb else ''
            if not room:
                return []
            chosen = [n for n in self.info.nodes.values() if n.room == room]
        else:
            chosen = [n for n in self.info.nodes.values()
                      if not self.level or self.level in n.level.split(';')]
        out = []
        for i, n in enumerate(sorted(chosen, key=lambda n: n.sid)):
            if n.sid in skip:
                continue
            text = '%s %s' % (n.sid, node_text(n.kind, n.label, self.cfg.label_chars, self.cfg.viewpoint_items))
            out.append(TextItem('node_labels', i, n.x, n.y + 0.3, 2.2, self.cfg.label_size, 'label', text))
        return out
