"""The executive's observation sink on :mod:`osmag_llm.map.observations` (ROS-free): one writer per map.

During a search it collects; :meth:`ObservationRecorder.commit` (once, at the end of the search, also after a
preemption) writes the observations file atomically:
* a detection at an object node that names the object, without the object seen -> a miss of that node; at a
  viewpoint whose list names it -> those items are missed from that viewpoint (other items of the list keep their
  weight);
* the object seen at or above ``min_confidence`` -> the node missed in this search that names it moves there (a
  moved object keeps its stable id); else the response node it was seen from, when that is an object node naming
  it; else the map's object node of it within ``SAME_THING_M`` of the sighting (the same thing seen again); else a
  new object node.
A refused or failed write returns the reason (the search result carries it) and keeps the file as it was.
:meth:`ObservationRecorder.follow` hands the merged map (map + observations) to the executive's other readers of
the map (the retriever's sweep, views and twins; the map approach poses) at once and after every commit.
"""
import logging
import math
from typing import Callable, List, Optional, Tuple

from osmag_llm.map.observations import Observations, map_version, names_object, sighting_problem, unknown_level

from .interfaces import ObservationSink

log = logging.getLogger('osmag_llm.executive')
Position = Tuple[float, float, float]
SAME_THING_M = 1.0      # a sighting this near a map node of the same object updates that node (no new node)


class ObservationRecorder(ObservationSink):

    def __init__(self, map_file: str, obs_file: str, min_confidence: float = 0.5, observer: str = 'search_executive',
                 on_written: Optional[Callable[[str], None]] = None,
                 to_map: Optional[Callable[[str, Position], Optional[Position]]] = None):
        if not 0.0 <= float(min_confidence) <= 1.0:
            raise ValueError('record_min_confidence must be in [0, 1], got %r' % min_confidence)
        self.map_file, self.obs_file = map_file, obs_file
        self.min_confidence, self.observer = float(min_confidence), observer
        self.on_written = on_written
        self.to_map = to_map
        self.obs = Observations(map_file, obs_file)
        self._misses = []           # type: List[str]
        self._item_misses = []      # type: List[Tuple[str, str]]   (viewpoint sid, item)
        self._seen = None           # type: Optional[tuple]
        self.last_note = ''
        self._followers = []        # type: list

    @property
    def merged(self):
        """The map with the observations as last read or written."""
        return self.obs.merged

    def follow(self, *users) -> None:
        """``user.use_map(merged map)`` now and after every commit (also a refused one, which rereads the file)."""
        self._followers.extend(users)
        self._share()

    def _share(self) -> None:
        for u in self._followers:
            u.use_map(self.obs.merged)

    def version(self) -> str:
        return map_version(self.map_file, self.obs_file)

    # ---- ObservationSink
    def missed(self, node, object_name):
        if node.kind == 'object' and names_object(node.label, object_name) and node.node_id not in self._misses:
            self._misses.append(node.node_id)
        elif node.kind == 'viewpoint':
            n = self.obs.merged.semantic_nodes.get(node.node_id)
            for item in (n.observed if n is not None else []):
                if names_object(item, object_name) and (node.node_id, item) not in self._item_misses:
                    self._item_misses.append((node.node_id, item))

    def seen(self, node, object_name, position, level, confidence, frame_id=''):
        bad = sighting_problem(object_name, position, confidence)
        if bad:
            self.last_note = 'sighting not recorded: %s' % bad
            log.warning('executive: %s', self.last_note)
            return
        bad = unknown_level(self.obs.merged, _sighting_level(node, level))
        if bad:
            self.last_note = 'sighting not recorded: %s' % bad
            log.warning('executive: %s', self.last_note)
            return
        if confidence < self.min_confidence:
            self.last_note = 'seen with confidence %.2f < record_min_confidence %.2f: not recorded' % (
                confidence, self.min_confidence)
            return
        self._seen = (node, object_name, tuple(position), level, confidence, frame_id)

    def _map_position(self, seen):
        """(x, y, z) of the sighting in the map frame and '', or None and why not (no transform)."""
        node, _, pos, _, _, frame = seen
        try:
            if self.to_map is not None:
                pos = self.to_map(frame or node.frame_id, pos)
        except ValueError as exc:
            return None, str(exc)
        return (pos, '') if pos is not None else (None, 'no transform of the detection into the map frame')

    def _record_sighting(self, seen, pos, why: str, move: str) -> bool:
        """The sighting at map position ``pos`` into the observations (True), or a note and a warning when it
        cannot be recorded (``why``: no transform; a position in no area, ...): the search's misses are still
        written."""
        node, obj, _, level, conf, _ = seen
        try:
            if pos is None:
                raise ValueError(why)
            self.obs.seen(obj, pos[0], pos[1], _sighting_level(node, level), conf, self.observer, move_sid=move,
                          z=pos[2])
        except ValueError as exc:
            self.last_note = 'sighting not recorded: %s' % exc
            log.warning('executive: %s', self.last_note)
            return False
        return True

    def _same_thing(self, seen, pos) -> str:
        """The map's object node naming the object within ``SAME_THING_M`` of ``pos`` (same level), the nearest;
        '' when none.  Seen again from another response node (the kettle from the pantry's water cooler), it is
        that thing seen again, not a new one: each such search used to add a node."""
        if pos is None:
            return ''
        node, obj, _, level, _, _ = seen
        m = self.obs.merged
        spell = m.level_speller()
        lv = spell(_sighting_level(node, level))
        near = [(d, sid) for d, sid in ((math.hypot(n.x - pos[0], n.y - pos[1]), sid)
                                        for sid, n in m.semantic_nodes.items()
                                        if n.kind == 'object' and names_object(n.label, obj)
                                        and (not lv or spell(n.level) == lv)) if d <= SAME_THING_M]
        return min(near)[1] if near else ''

    def commit(self) -> str:
        misses, seen, item_misses = self._misses, self._seen, self._item_misses
        self._misses, self._seen, self._item_misses = [], None, []
        if not misses and seen is None and not item_misses:
            return ''
        try:
            move = ''
            pos, why = self._map_position(seen) if seen is not None else (None, '')
            if seen is not None:
                node, obj = seen[0], seen[1]
                cands = [sid for sid in misses if sid in self.obs.merged.semantic_nodes and
                         names_object(self.obs.merged.semantic_nodes[sid].label, obj)]
                if cands:
                    move = cands[0]
                elif node.kind == 'object' and names_object(node.label, obj):
                    move = node.node_id
                else:
                    move = self._same_thing(seen, pos)
            if seen is not None and not self._record_sighting(seen, pos, why, move):
                move = ''                       # refused: the node it would have moved is missed like the rest
            for sid in misses:
                if sid != move:
                    self.obs.missed(sid)
            for sid, item in item_misses:
                self.obs.missed_item(sid, item)
            if seen is not None and seen[0].kind == 'viewpoint':
                self.obs.item_seen(seen[0].node_id, seen[1])
            err = self.obs.write()
        except Exception as exc:  # noqa: BLE001 - a failed write never costs the search result
            err = '%s: %s' % (type(exc).__name__, exc)
        if err:
            try:
                self.obs.reload()
            except Exception as exc:  # noqa: BLE001
                err += '; reload failed: %s' % exc
            self._share()
            return err
        self._share()
        log.info('executive: observations written to %s (%d miss(es)%s)', self.obs_file,
                 len(misses) + len(item_misses), ', 1 sighting' if seen is not None else '')
        if self.on_written is not None:
            try:
                self.on_written(self.version())
            except Exception as exc:  # noqa: BLE001
                log.warning('executive: map version not published: %s', exc)
        return ''


def _sighting_level(node, level: str) -> str:
    """The level a sighting is recorded on: the detection's, else the response node's first."""
    return level or (node.levels()[0] if node.levels() else '')
