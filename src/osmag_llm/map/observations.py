"""Observations beside a map (the lifelong map, docs/executive.md "Observations"): what searches saw and missed.

The map file is never rewritten by the robot.  The observations file is an OSM XML overlay of semantic nodes:

* a ``<node>`` whose ``id`` is an object or viewpoint node of the map **replaces** that node (a miss at it, or the
  object found elsewhere: the node moved); the id of any other node of the map (an area vertex, the root) is
  refused.  It carries every tag of the node it replaces, ``semantic_osmAG:id`` pinned to the
  node's stable id (so a moved node keeps it), and the observation keys below;
* a ``<node>`` with an id the map does not have is a **new** object node (seen where the map had none).

Keys: ``semantic_osmAG:last_seen`` / ``semantic_osmAG:last_missed`` (UTC, ISO 8601), ``semantic_osmAG:missed_count``
(misses since it was last seen), ``semantic_osmAG:seen_by`` (who saw it), ``semantic_osmAG:missed_items`` (a
viewpoint: the items of its list a search from it did not see, comma-separated); ``semantic_osmAG:source`` and
``semantic_osmAG:confidence`` keep their meanings (a new node: ``source`` = the observer, ``confidence`` = the
detection's).  Both map models merge it the same way when they load (:func:`load_map_with_observations`; C++
``osmag::loadMapWithObservations``); the content hash of the merged map covers both files.

Writes are atomic (temp file + rename); :meth:`Observations.write` refuses when the file changed since it was read;
every write first keeps the previous version as revision N in ``<file>.history/`` (``osmag history --revert N``).
"""
import datetime
import hashlib
import math
import numbers
import os
import re
from typing import Dict, List, Optional, Tuple

from lxml import etree

from . import semantic_keys as K
from .errors import MapError
from .geo import LocalTangentPlane
from .geometry import boundary_distance
from .levels import on_level
from .xml_io import directory_lock, parse_osm_bytes, read_osm_file, tree_to_bytes, write_atomic

LAST_SEEN = 'semantic_osmAG:last_seen'
LAST_MISSED = 'semantic_osmAG:last_missed'
MISSED_COUNT = 'semantic_osmAG:missed_count'
SEEN_BY = 'semantic_osmAG:seen_by'
MISSED_ITEMS = 'semantic_osmAG:missed_items'
OBSERVATION_KEYS = (LAST_SEEN, LAST_MISSED, MISSED_COUNT, SEEN_BY, MISSED_ITEMS)
EMPTY = b"<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='osmag_llm observations'/>\n"


def resolve_path(path: str) -> str:
    """An observations path as the nodes take it: ``~`` expanded; a relative path is under ``$ROS_HOME`` (default
    ``~/.ros``), so the simulator and ``make demo`` never write beside the maps of the package."""
    if not path:
        return ''
    path = os.path.expanduser(path)
    if os.path.isabs(path):
        return path
    home = os.environ.get('ROS_HOME') or os.path.join(os.path.expanduser('~'), '.ros')
    return os.path.join(home, path)


def _now() -> str:
    return datetime.datetime.utcnow().replace(microsecond=0).isoformat() + 'Z'


def _tags(el) -> Dict[str, str]:
    return dict((t.get('k'), t.get('v', '')) for t in el.findall('tag') if t.get('k') is not None)


def _set_tag(el, key: str, value: Optional[str]) -> None:
    for t in el.findall('tag'):
        if t.get('k') == key:
            if value is None:
                el.remove(t)
            else:
                t.set('v', value)
            return
    if value is not None:
        t = etree.SubElement(el, 'tag')
        t.set('k', key)
        t.set('v', value)


def read_observations(path: str) -> Tuple[object, bytes]:
    """(tree, bytes) of an observations file; an absent file is empty.  MapError names the file for bad content."""
    if not os.path.exists(path):
        return parse_osm_bytes(EMPTY, path), b''
    tree, data = read_osm_file(path)
    if tree.getroot().tag != 'osm':
        raise MapError('not an observations file (root <%s>, expected <osm>)' % tree.getroot().tag, path)
    seen = set()
    for el in tree.getroot():
        if not isinstance(el.tag, str):         # a comment or processing instruction: kept, not read
            continue
        if el.tag != 'node' or not el.get('id'):
            raise MapError('an observations file holds only <node id=...> elements', path, el.sourceline,
                           '<%s>' % el.tag)
        if el.get('id') in seen:
            raise MapError('duplicate node id (one observation per node)', path, el.sourceline,
                           '<node id=%s>' % el.get('id'))
        seen.add(el.get('id'))
    return tree, data


def _semantic(el) -> bool:
    """A map ``<node>`` that is an object or a viewpoint (what an observation may replace)."""
    return any(t.get('k') in (K.OBJECT_NAME, K.OBSERVED_OBJECT) for t in el.findall('tag'))


def merge_tree(map_tree, obs_tree, obs_path: str = '') -> int:
    """Merge the overlay into the map's lxml tree in place: replace nodes by id, append new ones (after the last
    node, so ways stay after nodes).  Returns how many observation nodes were merged.  MapError (naming
    ``obs_path``) for a node that would replace one of the map that is no object or viewpoint: an area's vertex or
    the root would move the map's geometry."""
    root = map_tree.getroot()
    nodes = root.findall('node')
    by_id = dict((el.get('id'), el) for el in nodes)
    last = nodes[-1] if nodes else None
    n = 0
    for el in obs_tree.getroot().findall('node'):
        old = by_id.get(el.get('id'))
        if old is not None and not _semantic(old):
            raise MapError('node %s of the map is no object or viewpoint (an area vertex or the root): an '
                           'observation may replace only those' % el.get('id'), obs_path, el.sourceline,
                           '<node id=%s>' % el.get('id'))
        new = etree.fromstring(etree.tostring(el))
        for a, b in zip(new.iter(), el.iter()):   # the overlay's own lines (what _merged's messages name)
            if b.sourceline:
                a.sourceline = b.sourceline
        new.tail = '\n  '
        if old is not None:
            old.getparent().replace(old, new)
            if old is last:
                last = new
        else:
            if last is None:
                root.insert(0, new)
            else:
                last.addnext(new)
            last = new
        by_id[el.get('id')] = new
        n += 1
    return n


def load_map_with_observations(map_path: str, obs_path: str = ''):
    """The map with the observations merged (``obs_path`` '' or absent: the map alone); its ``content_hash`` is
    sha256 over both files."""
    from .loader import load_map
    if not obs_path or not os.path.exists(obs_path):
        return load_map(map_path)
    otree, odata = read_observations(obs_path)
    return _merged(map_path, otree, odata, obs_path)


def _merged(map_path: str, otree, odata: bytes, obs_path: str = ''):
    """The merged map; an error or warning about an observation node names the observations file and its line
    there (``obs.osm:4: node -12: lat 'abc' is not a number``), not the map's."""
    from .loader import build_map
    tree, data = read_osm_file(map_path)
    merge_tree(tree, otree, obs_path)
    ids = set(el.get('id') for el in otree.getroot().findall('node'))

    def overlay(element: str) -> bool:      # "node <id>" or "node <id> '<label>'" (the id may hold spaces)
        return element.startswith('node ') and element[5:].split(" '", 1)[0] in ids

    try:
        m = build_map(tree, map_path, data + b'\n<!-- observations -->\n' + odata)
    except MapError as exc:
        if overlay(exc.element):
            raise MapError(exc.message, obs_path or '<observations>', exc.line, exc.element) from None
        raise
    for w in m.warnings:
        if overlay(w.element):
            w.element = '%s%s: %s' % (obs_path or '<observations>', ':%d' % w.line if w.line else '', w.element)
            w.line = None
    return m


def map_version(map_path: str, obs_path: str = '') -> str:
    """The content hash of the merged map (what ``osmag/map_version`` publishes), without building the model."""
    h = hashlib.sha256()
    with open(map_path, 'rb') as f:
        h.update(f.read())
    if obs_path and os.path.exists(obs_path):
        h.update(b'\n<!-- observations -->\n')
        with open(obs_path, 'rb') as f:
            h.update(f.read())
    return h.hexdigest()


MISS_PENALTY = 0.15        # retrieval: node score malus per miss since last seen (at most MAX_MISSES of them)
MAX_MISSES = 3
ITEM_MISS_PENALTY = MISS_PENALTY * MAX_MISSES   # retrieval: malus of an item a search from its viewpoint did not see
SEEN_BONUS = 0.1           # retrieval: node score bonus of a node seen by a search (its position is confirmed)


def missed_count(tags: Dict[str, str]) -> int:
    """``semantic_osmAG:missed_count`` as a count: a whole number (``2`` or ``2.0``); anything else (negative, not a
    number, a fraction) counts as 0 misses, as when the node was never missed."""
    raw = (tags.get(MISSED_COUNT) or '').strip()
    try:
        v = float(raw)
    except ValueError:
        return 0
    return int(v) if math.isfinite(v) and v >= 0 and v == int(v) and v < 1e9 else 0


def observation_term(tags: Dict[str, str]) -> float:
    """The offline retriever's ``observed`` node-score term (docs/executive.md, "Observations"): recently seen
    nodes up, missed ones down: ``SEEN_BONUS`` when seen and not missed since, ``-MISS_PENALTY`` per miss since."""
    missed = missed_count(tags)
    if missed:
        return -MISS_PENALTY * min(missed, MAX_MISSES)
    return SEEN_BONUS if tags.get(LAST_SEEN) else 0.0


def missed_items(tags: Dict[str, str]) -> List[str]:
    """The items of a viewpoint's list that a search from it did not see (``semantic_osmAG:missed_items``), each
    once, in file order."""
    out = []  # type: List[str]
    for x in (tags.get(MISSED_ITEMS) or '').split(','):
        x = x.strip()
        if x and x not in out:
            out.append(x)
    return out


NOTE_ITEMS, NOTE_ITEM_CHARS = 5, 40     # the prompt names at most this many missed items, each this long at most


def observation_note(tags: Dict[str, str]) -> str:
    """What the LLM sees of a node's observations (docs/executive.md, "Observations"): ``last seen 2026-12-12``,
    ``missed 2x, last 2026-12-12``, both, or '' for a node no search has observed. Dates only (UTC)."""
    parts = []
    if tags.get(LAST_SEEN):
        parts.append('last seen %s' % tags[LAST_SEEN][:10])
    missed = missed_count(tags)
    if missed:
        parts.append('missed %dx, last %s' % (missed, (tags.get(LAST_MISSED) or '?')[:10]))
    items = [x if len(x) <= NOTE_ITEM_CHARS else x[:NOTE_ITEM_CHARS] + '...' for x in missed_items(tags)]
    if items:
        more = ' and %d more' % (len(items) - NOTE_ITEMS) if len(items) > NOTE_ITEMS else ''
        parts.append('not seen from here: %s%s, last %s' % (', '.join(items[:NOTE_ITEMS]), more,
                                                           (tags.get(LAST_MISSED) or '?')[:10]))
    return '; '.join(parts)


def _singular(w: str) -> str:
    """A word and its English plural folded to one stem (batteries, shelves, knives, benches, boxes, glasses, cups).
    Singulars whose plural is ambiguous fold the same way: ``ie`` like ``y`` (cookie, cookies -> cooky), ``ve`` and
    ``fe`` like ``f`` (stove, stoves -> stof; knife, knives -> knif), ``che`` like ``ch`` (niche, niches -> nich)."""
    if len(w) <= 3:
        return w
    if w.endswith('ies') and len(w) > 4:
        return w[:-3] + 'y'
    if w.endswith('ves'):
        return w[:-3] + 'f'
    if w.endswith(('ches', 'shes', 'xes', 'sses', 'zzes')):
        return w[:-2]
    if w.endswith('ie'):
        return w[:-2] + 'y'
    if w.endswith(('ve', 'fe')):
        return w[:-2] + 'f'
    if w.endswith('che'):
        return w[:-1]
    if w.endswith('s') and not w.endswith('ss'):
        return w[:-1]
    return w


def _words(s: str) -> List[str]:
    return [_singular(w) for w in re.findall(r'[a-z0-9]+', s.lower())]


def label_words(label: str) -> List[str]:
    """A label's words as :func:`names_object` compares them (lower case, plurals folded)."""
    return _words(label)


def names_object(label: str, object_name: str) -> bool:
    """True when a node label names the object: every word of the shorter is in the longer and both end in the
    same word, the head noun (plurals folded): an electric kettle is a kettle, an umbrella stand no umbrella."""
    a, b = _words(label), _words(object_name)
    if not a or not b or a[-1] != b[-1]:
        return False
    short, long_ = (a, b) if len(a) <= len(b) else (b, a)
    return all(w in long_ for w in short)


class Observations(object):
    """The observations of one map, read once; ``seen`` / ``missed`` edit it in memory, :meth:`write` stores it."""

    def __init__(self, map_path: str, obs_path: str):
        if os.path.realpath(obs_path) == os.path.realpath(map_path):
            raise ValueError('the observations file must not be the map itself: %s' % obs_path)
        self.map_path, self.path = map_path, obs_path
        from .loader import load_map
        self.base = load_map(map_path)          # the map as mapped (ids, tags of the nodes being replaced)
        self.reload()

    def reload(self) -> None:
        self.tree, data = read_observations(self.path)
        self.read_hash = hashlib.sha256(data).hexdigest() if data else ''
        self.merged = load_map_with_observations(self.map_path, self.path)
        self.dirty = False

    def _el(self, osm_id: str):
        for el in self.tree.getroot().findall('node'):
            if el.get('id') == osm_id:
                return el
        return None

    def _overlay_of(self, sid: str):
        """The overlay element of the merged map's node ``sid`` (copied from the map on first use)."""
        n = self.merged.semantic_nodes.get(sid)
        if n is None:
            return None, None
        el = self._el(n.id)
        if el is None:
            src = None
            for e in self.base.tree.getroot().findall('node'):
                if e.get('id') == n.id:
                    src = e
                    break
            if src is None:
                return None, None
            el = etree.fromstring(etree.tostring(src))
            for a in list(el.attrib):
                if a not in ('id', 'lat', 'lon', 'visible'):
                    del el.attrib[a]
            el.tail = '\n  '
            self.tree.getroot().append(el)
        _set_tag(el, K.STABLE_ID, sid)
        return n, el

    def missed(self, sid: str, when: str = '') -> bool:
        """A search looked at node ``sid`` and did not see its object.  False when the node is unknown."""
        n, el = self._overlay_of(sid)
        if el is None:
            return False
        count = missed_count(_tags(el)) + 1
        _set_tag(el, MISSED_COUNT, str(count))
        _set_tag(el, LAST_MISSED, when or _now())
        self.dirty = True
        return True

    def missed_item(self, sid: str, item: str, when: str = '') -> bool:
        """A search looked from viewpoint ``sid`` for ``item`` of its list and did not see it.  False when the node
        is unknown or does not list the item."""
        n = self.merged.semantic_nodes.get(sid)
        if n is None or item not in n.observed:
            return False
        n, el = self._overlay_of(sid)
        items = missed_items(_tags(el))
        if item not in items:
            items.append(item)
        _set_tag(el, MISSED_ITEMS, ', '.join(items))
        _set_tag(el, LAST_MISSED, when or _now())
        self.dirty = True
        return True

    def item_seen(self, sid: str, object_name: str) -> bool:
        """The object was seen from viewpoint ``sid``: its items naming the object are no longer missed."""
        n = self.merged.semantic_nodes.get(sid)
        if n is None or not missed_items(n.tags):
            return False
        n, el = self._overlay_of(sid)
        items = [x for x in missed_items(_tags(el)) if not names_object(x, object_name)]
        _set_tag(el, MISSED_ITEMS, ', '.join(items) if items else None)
        self.dirty = True
        return True

    def seen(self, object_name: str, x: float, y: float, level: str, confidence: float, seen_by: str,
             move_sid: str = '', when: str = '', z: Optional[float] = None) -> str:
        """The object was seen at (x, y) on ``level``: node ``move_sid`` moves there (keeping its stable id), or
        a new object node is added.  Returns the node's stable id ('' for a new node: the loader derives it).
        ValueError (nothing changed) for what cannot be a sighting: :func:`sighting_problem`, a level the map does
        not have, or a position in no area of that level (a node there would be in no room)."""
        bad = sighting_problem(object_name, (x, y, z if z is not None else 0.0), confidence) or \
            (text_problem('seen by', seen_by) if seen_by else '')
        if bad:
            raise ValueError('sighting of %r: %s' % (object_name, bad))
        bad = unknown_level(self.merged, level)
        if bad:
            raise ValueError('sighting of %r: %s' % (object_name, bad))
        level = self.merged.level_speller()(level)      # as the map spells it ("1.0" -> "1")
        area = self.merged.area_at((x, y), level or None) or _near_area(self.merged, (x, y), level)
        if area is None:
            raise ValueError('sighting of %r: (%.2f, %.2f) is in no area%s of the map (nor within %.1f m of one)'
                             % (object_name, x, y, ' on level %s' % level if level else '', SIGHTING_SNAP_M))
        when = when or _now()
        lat, lon = LocalTangentPlane(self.merged.origin_lat, self.merged.origin_lon).inverse(x, y)
        if move_sid:
            n, el = self._overlay_of(move_sid)
        else:
            n, el = None, None
        if el is None:
            el = etree.SubElement(self.tree.getroot(), 'node')
            ids = [int(e.get('id')) for e in self.base.tree.getroot().findall('node') if _is_int(e.get('id'))]
            ids += [int(e.get('id')) for e in self.tree.getroot().findall('node') if _is_int(e.get('id'))]
            el.set('id', str(min([0] + ids) - 1))
            el.set('visible', 'true')
            el.tail = '\n  '
            _set_tag(el, K.OBJECT_NAME, object_name)
            _set_tag(el, K.SOURCE, seen_by)
            _set_tag(el, K.CONFIDENCE, '%.3f' % confidence)
            move_sid = ''
        el.set('lat', '%.11f' % lat)
        el.set('lon', '%.11f' % lon)
        _set_tag(el, K.LEVEL, level or (n.level if n is not None else '0'))
        _set_tag(el, K.PARENT, area.id if area is not None else None)
        if z is not None:
            _set_tag(el, K.Z, '%.3f' % z)
        _set_tag(el, LAST_SEEN, when)
        _set_tag(el, SEEN_BY, seen_by)
        _set_tag(el, MISSED_COUNT, '0')
        self.dirty = True
        return move_sid

    def write(self) -> str:
        """Store the observations atomically; '' on success, else why not (nothing is written then)."""
        if not self.dirty:
            return ''
        try:
            d = os.path.dirname(os.path.abspath(self.path))
            if not os.path.isdir(d):
                os.makedirs(d)
            with directory_lock(history_dir(self.path)):        # writers take turns: compare, keep, replace
                cur = ''
                if os.path.exists(self.path):
                    with open(self.path, 'rb') as f:
                        cur = hashlib.sha256(f.read()).hexdigest()
                if cur != self.read_hash:
                    return 'observations file %s changed since it was read: not overwritten' % self.path
                data = tree_to_bytes(self.tree)
                # never write what cannot be read back, or what the map does not load with (a far sighting)
                merged = _merged(self.map_path, parse_osm_bytes(data, self.path), data, self.path)
                if os.path.exists(self.path):
                    _keep_revision(self.path)
                write_atomic(os.path.realpath(self.path), data)     # a symlinked file: its target, the link stays
        except MapError as exc:
            return 'observations not written to %s: the map would not load with them: %s' % (self.path, exc)
        except OSError as exc:
            return 'cannot write observations file %s: %s' % (exc.filename or self.path, exc.strerror or exc)
        self.tree, self.read_hash = parse_osm_bytes(data, self.path), hashlib.sha256(data).hexdigest()
        self.merged, self.dirty = merged, False
        return ''


def text_problem(what: str, text) -> str:
    """Why ``text`` cannot go into an observations file ('' when it can): not a string, empty, or holding a
    character XML cannot carry or a line break (control characters, U+FFFE / U+FFFF, surrogates)."""
    if not isinstance(text, str) or not text.strip():
        return '%s %r is empty or not text' % (what, text)
    if any(ord(c) < 32 or ord(c) == 127 or 0xD800 <= ord(c) <= 0xDFFF or ord(c) in (0xFFFE, 0xFFFF) for c in text):
        return '%s %r has control or non-XML characters' % (what, text)
    return ''


def sighting_problem(object_name, position, confidence) -> str:
    """Why a detection cannot be a sighting ('' when it can): the object's name (:func:`text_problem`), a position
    of three finite numbers, a confidence in [0, 1] (numbers: int, float or numpy's; not text, not bool)."""
    bad = text_problem('object name', object_name)
    if bad:
        return bad
    try:
        xyz = list(position)
    except TypeError:
        return 'position %r is not three numbers' % (position,)
    if len(xyz) != 3 or not all(_finite_number(v) for v in xyz):
        return 'position %r is not three finite numbers' % (tuple(xyz),)
    if not _finite_number(confidence) or not 0.0 <= float(confidence) <= 1.0:
        return 'confidence %r is not a number in [0, 1]' % (confidence,)
    return ''


def _finite_number(v) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(float(v))


SIGHTING_SNAP_M = 0.5      # a sighting this close outside an area (a thing on a shelf in the wall line) is in it


def _near_area(osm_map, p, level: str):
    """The area (rooms before structures) whose outline is nearest ``p``, within SIGHTING_SNAP_M, on ``level``."""
    best = None
    for a in osm_map.areas.values():
        if (level and level not in a.levels) or len(a.polygon) < 3:
            continue
        d = boundary_distance(p, a.polygon)
        if d <= SIGHTING_SNAP_M and (best is None or (a.is_structure, d) < best[0]):
            best = ((a.is_structure, d), a)
    return best[1] if best else None


def unknown_level(osm_map, level: str) -> str:
    """Why ``level`` cannot hold a sighting on this map ('' when it can): a level no area or passage of the map is
    on (a node there would lie in no room).  '' for no level, and on a map without levels."""
    levels = osm_map.levels()
    if not level or not levels or on_level(levels, level):
        return ''
    return 'level %r is not a level of the map (levels: %s)' % (level, ', '.join(levels))


def _is_int(s) -> bool:
    try:
        int(s)
        return True
    except (TypeError, ValueError):
        return False


def history_dir(obs_path: str) -> str:
    return obs_path + '.history'


def revisions(obs_path: str) -> List[Tuple[int, str]]:
    """[(N, path)] of the kept previous versions, oldest first."""
    d = history_dir(obs_path)
    if not os.path.isdir(d):
        return []
    out = []
    for name in os.listdir(d):
        m = re.match(r'^(\d{4,})\.osm$', name)
        if m and os.path.isfile(os.path.join(d, name)):
            out.append((int(m.group(1)), os.path.join(d, name)))
    return sorted(out)


def _keep_revision(obs_path: str) -> str:
    d = history_dir(obs_path)
    if not os.path.isdir(d):
        os.makedirs(d)
    revs = revisions(obs_path)
    n = revs[-1][0] + 1 if revs else 1
    with open(obs_path, 'rb') as f:
        data = f.read()
    out = os.path.join(d, '%04d.osm' % n)
    write_atomic(out, data)
    return out


def revert(obs_path: str, n: int, map_path: str = '') -> str:
    """Make revision ``n`` the current observations again (the current version is kept as a new revision).  With
    ``map_path``: refused (ValueError / MapError, nothing changed) when the observations file is the map itself,
    or when the map would not load with the revision (it may predate the map)."""
    if map_path and os.path.realpath(obs_path) == os.path.realpath(map_path):
        raise ValueError('the observations file must not be the map itself: %s' % obs_path)
    if not os.path.isdir(history_dir(obs_path)):
        raise ValueError('no revision %d of %s (have: none)' % (n, obs_path))
    with directory_lock(history_dir(obs_path)):          # as Observations.write: one writer at a time
        return _revert_locked(obs_path, n, map_path)


def _revert_locked(obs_path: str, n: int, map_path: str) -> str:
    revs = dict(revisions(obs_path))
    if n not in revs:
        raise ValueError('no revision %d of %s (have: %s)' % (n, obs_path, ', '.join(str(k) for k in sorted(revs))
                                                             or 'none'))
    with open(revs[n], 'rb') as f:
        data = f.read()
    rtree, _ = read_observations(revs[n])
    if map_path:
        try:
            _merged(map_path, rtree, data, revs[n])
        except MapError as exc:
            raise MapError('revision %d does not fit the map %s: %s' % (n, map_path, exc.message), exc.path,
                           exc.line, exc.element) from None
    kept = _keep_revision(obs_path) if os.path.exists(obs_path) else ''
    try:
        write_atomic(os.path.realpath(obs_path), data)
    except OSError:
        if kept:        # the current version stays current: no revision of it is kept twice
            os.unlink(kept)
        raise
    return revs[n]


def list_observations(osm_map) -> List[Dict[str, str]]:
    """Semantic nodes of a merged map that carry observation keys (for ``osmag history``)."""
    out = []
    for sid, n in osm_map.semantic_nodes.items():
        if any(k in n.tags for k in OBSERVATION_KEYS):
            area = osm_map.areas.get(n.room) if n.room else None
            out.append({'id': sid, 'label': n.label, 'room': area.name if area is not None else '',
                        'level': n.level, 'x': '%.2f' % n.x, 'y': '%.2f' % n.y,
                        'last_seen': n.tags.get(LAST_SEEN, ''), 'last_missed': n.tags.get(LAST_MISSED, ''),
                        'missed_count': n.tags.get(MISSED_COUNT, ''), 'seen_by': n.tags.get(SEEN_BY, ''),
                        'missed_items': ', '.join(missed_items(n.tags))})
    return sorted(out, key=lambda d: (d['last_seen'] or d['last_missed'], d['id']), reverse=True)
