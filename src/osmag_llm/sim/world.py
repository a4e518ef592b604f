"""The simulated world's truth: where the objects really are (which need not be where the map says), obstacles,
and where the robot starts.

A world file (YAML, e.g. ``config/sim/worlds/demo_building.yaml``)::

    map: ../../../maps/demo_building.osm   # relative to the world file; the node's ~osmag_file overrides it
    robot: {x: 8.0, y: 10.0, yaw: 0.0, level: "1"}   # start pose in the osmag frame
    map_objects: true                       # every object node of the map, at its position (default true)
    remove:                                 # mapped objects that are gone
      - {label: vacuum cleaner, room: storage room}
    move:                                   # mapped objects that moved since mapping
      - {id: ocf410c, x: 11.6, y: 17.4, z: 1.0}
    add:                                    # objects that were never mapped
      - {id: measuring_cup, label: measuring cup, x: 16.75, y: 15.0, z: 1.0, size: [0.1, 0.1, 0.12]}
    obstacles:                              # full-height boxes (walls for the laser, the camera, collisions)
      - {x: 20.0, y: 10.0, size: [0.6, 0.6]}
    sizes: {chair: [0.5, 0.5, 0.9]}         # per-label box sizes (w, d, h), over the built-in table

A mapped object is selected by ``id`` (its stable id, ``o…``) or by ``label`` (+ ``room``, the area name, when the
label is not unique); a selector that matches nothing, or several, is an error naming the entry.
Positions are metres in the osmag frame; ``z`` is the height of the object's centre above its level's floor;
``level`` defaults to the robot's level (added objects) or the object's mapped level (moved objects).
"""
import math
import os
import zlib
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

from osmag_llm.map import OBJECT, load_map

from osmag_llm.map.walls import box_edges, level_walls

#: (width, depth, height) in metres by label word; the first key contained in a label wins
DEFAULT_SIZES = [
    ('measuring cup', (0.10, 0.10, 0.12)), ('cup', (0.09, 0.09, 0.11)), ('mug', (0.09, 0.09, 0.10)),
    ('kettle', (0.20, 0.16, 0.25)), ('microwave', (0.50, 0.40, 0.30)), ('coffee machine', (0.30, 0.35, 0.40)),
    ('fridge', (0.70, 0.70, 1.80)), ('refrigerator', (0.70, 0.70, 1.80)), ('freezer', (0.90, 0.60, 0.85)),
    ('dish rack', (0.45, 0.30, 0.20)), ('sink', (0.60, 0.45, 0.20)), ('table', (1.20, 0.80, 0.75)),
    ('desk', (1.40, 0.70, 0.75)), ('chair', (0.50, 0.50, 0.90)), ('sofa', (2.00, 0.90, 0.85)),
    ('armchair', (0.80, 0.80, 0.90)), ('shelf', (0.40, 1.20, 1.80)), ('bookshelf', (0.35, 1.00, 2.00)),
    ('cabinet', (0.50, 0.60, 1.30)), ('monitor', (0.55, 0.20, 0.35)), ('laptop', (0.35, 0.25, 0.05)),
    ('tv', (1.20, 0.10, 0.70)), ('television', (1.20, 0.10, 0.70)), ('whiteboard', (1.80, 0.05, 1.20)),
    ('projector screen', (2.00, 0.05, 1.50)), ('projector', (0.35, 0.30, 0.15)), ('printer', (0.50, 0.45, 0.40)),
    ('photocopier', (0.70, 0.65, 1.20)), ('plant', (0.40, 0.40, 1.00)), ('toilet', (0.40, 0.65, 0.80)),
    ('hand dryer', (0.30, 0.20, 0.30)), ('dispenser', (0.30, 0.15, 0.35)), ('vending machine', (0.90, 0.80, 1.80)),
    ('fire extinguisher', (0.20, 0.20, 0.55)), ('water cooler', (0.35, 0.35, 1.20)), ('ladder', (0.50, 0.20, 2.00)),
    ('vacuum', (0.35, 0.35, 0.60)), ('cardboard box', (0.50, 0.40, 0.40)), ('toolbox', (0.50, 0.25, 0.25)),
    ('workbench', (1.80, 0.80, 0.90)), ('robot arm', (0.40, 0.40, 0.90)), ('mobile robot', (0.60, 0.50, 0.50)),
    ('3d printer', (0.50, 0.50, 0.60)), ('oscilloscope', (0.35, 0.30, 0.20)), ('lectern', (0.60, 0.50, 1.10)),
    ('pillow', (0.45, 0.30, 0.15)), ('cushion', (0.45, 0.45, 0.15)), ('bench', (1.50, 0.45, 0.45)),
    ('reception desk', (2.00, 0.80, 1.10)),
]
FALLBACK_SIZE = (0.30, 0.30, 0.30)


class WorldError(ValueError):
    """A world file that cannot be used; the message names the file and the entry."""


@dataclass
class WorldObject:
    id: str
    label: str
    x: float
    y: float
    z: float                                # centre height above the level's floor
    level: str
    size: Tuple[float, float, float]        # width (along yaw), depth, height
    yaw: float = 0.0
    source: str = 'map'                     # map | moved | added
    room: str = ''                          # area name at its position ('' outside every room)
    color: Tuple[int, int, int] = (200, 60, 60)

    def corners(self) -> List[Tuple[float, float, float]]:
        """The 8 corners of the object's box (osmag frame, z above the floor)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        w, d, h = self.size
        out = []
        for ox in (-0.5, 0.5):
            for oy in (-0.5, 0.5):
                for oz in (-0.5, 0.5):
                    lx, ly = ox * w, oy * d
                    out.append((self.x + c * lx - s * ly, self.y + s * lx + c * ly, self.z + oz * h))
        return out


@dataclass
class Obstacle:
    x: float
    y: float
    sx: float
    sy: float
    yaw: float = 0.0
    level: str = ''

    def edges(self):
        return box_edges(self.x, self.y, self.sx, self.sy, self.yaw)


@dataclass
class StartPose:
    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    level: str = ''


@dataclass
class World:
    map_path: str
    osm_map: Any
    objects: List[WorldObject]
    obstacles: List[Obstacle] = field(default_factory=list)
    start: StartPose = field(default_factory=StartPose)
    source: str = ''                        # the world file ('' = generated from the map)
    _walls: Dict[Any, Any] = field(default_factory=dict, repr=False)

    def levels(self) -> List[str]:
        return self.osm_map.levels()

    def objects_on(self, level: str) -> List[WorldObject]:
        return [o for o in self.objects if o.level == level]

    def obstacles_on(self, level: str) -> List[Obstacle]:
        return [o for o in self.obstacles if not o.level or o.level == level]

    def walls(self, level: str, closed: Sequence[str] = ()):
        """Wall segments of ``level`` (passage gaps, closed passages shut, obstacles added); cached."""
        key = (level, tuple(sorted(closed)))
        if key not in self._walls:
            extra = [e for ob in self.obstacles_on(level) for e in ob.edges()]
            self._walls[key] = level_walls(self.osm_map, level, closed, extra)
        return self._walls[key]

    def find(self, object_id: str) -> Optional[WorldObject]:
        for o in self.objects:
            if o.id == object_id:
                return o
        return None


def default_size(label: str, sizes: Optional[Dict[str, Sequence[float]]] = None) -> Tuple[float, float, float]:
    low = label.lower()
    for key, val in (sizes or {}).items():
        if key.lower() in low:
            return _size3(val, 'sizes/%s' % key)
    for key, val in DEFAULT_SIZES:
        if key in low:
            return val
    return FALLBACK_SIZE


def label_color(label: str) -> Tuple[int, int, int]:
    """A stable, saturated colour for a label (same label, same colour)."""
    h = zlib.crc32(label.lower().encode('utf-8')) & 0xFFFFFF
    hue = (h % 360) / 60.0
    x = 1.0 - abs(hue % 2.0 - 1.0)
    r, g, b = [(1, x, 0), (x, 1, 0), (0, 1, x), (0, x, 1), (x, 0, 1), (1, 0, x)][int(hue) % 6]
    lo, hi = 40, 230
    return (int(lo + (hi - lo) * r), int(lo + (hi - lo) * g), int(lo + (hi - lo) * b))


def _size3(val, where) -> Tuple[float, float, float]:
    try:
        if isinstance(val, (int, float)):
            return (float(val),) * 3
        vals = [float(v) for v in val]
    except (TypeError, ValueError):
        raise WorldError('%s: size must be a number or [w, d, h], not %r' % (where, val))
    if len(vals) == 2:
        vals.append(min(vals))
    if len(vals) != 3 or min(vals) <= 0:
        raise WorldError('%s: size must be 1 to 3 positive numbers, not %r' % (where, val))
    return (vals[0], vals[1], vals[2])


def _float(entry, key, where, default=None):
    if key not in entry or entry[key] is None:
        if default is None:
            raise WorldError('%s: missing %r' % (where, key))
        return float(default)
    try:
        v = float(entry[key])
    except (TypeError, ValueError):
        raise WorldError('%s: %s must be a number, not %r' % (where, key, entry[key]))
    if not math.isfinite(v):
        raise WorldError('%s: %s must be finite' % (where, key))
    return v


def _room_name(osm_map, x, y, level) -> str:
    a = osm_map.area_at((x, y), level)
    return a.name if a is not None else ''


def map_objects(osm_map, sizes=None) -> List[WorldObject]:
    """One world object per object node of the map, where the map puts it (id = the stable id)."""
    out = []
    for sn in sorted(osm_map.semantic_nodes.values(), key=lambda n: n.sid):
        if sn.kind != OBJECT:
            continue
        size = default_size(sn.label, sizes)
        room = osm_map.areas[sn.room].name if sn.room in osm_map.areas else ''
        z = sn.z if sn.z is not None else size[2] / 2.0
        out.append(WorldObject(sn.sid, sn.label, sn.x, sn.y, z, sn.level, size, float(sn.yaw or 0.0), 'map', room,
                               label_color(sn.label)))
    return out


def _select(objects, entry, where, osm_map) -> WorldObject:
    mapped = [o for o in objects if o.source == 'map']
    if entry.get('id'):
        hits = [o for o in mapped if o.id == str(entry['id'])]
    elif entry.get('label'):
        hits = [o for o in mapped if o.label.lower() == str(entry['label']).lower()]
        if entry.get('room'):
            hits = [o for o in hits if o.room.lower() == str(entry['room']).lower()]
    else:
        raise WorldError('%s: select a mapped object by id or by label (+ room)' % where)
    if len(hits) != 1:
        what = ', '.join('%s (%s, %s)' % (o.id, o.label, o.room) for o in hits[:5])
        raise WorldError('%s: %s mapped objects match %r%s' % (where, len(hits) or 'no', dict(entry),
                                                               (': ' + what) if hits else ''))
    return hits[0]


def build_world(osm_map, spec: Optional[Dict[str, Any]] = None, map_path: str = '', source: str = '') -> World:
    """The world of ``spec`` (a parsed world file; None = every mapped object where the map puts it)."""
    spec = dict(spec or {})
    name = source or '<world>'
    levels = osm_map.levels()
    r = spec.get('robot') or {}
    start = StartPose(_float(r, 'x', name + ': robot', 0.0), _float(r, 'y', name + ': robot', 0.0),
                      _float(r, 'yaw', name + ': robot', 0.0), str(r.get('level', '') or (levels[0] if levels else '')))
    if levels and start.level not in levels:
        raise WorldError('%s: robot level %r is not a level of the map (%s)' % (name, start.level, ', '.join(levels)))
    sizes = spec.get('sizes') or {}
    if not isinstance(sizes, dict):
        raise WorldError('%s: sizes must be a mapping label -> [w, d, h]' % name)
    objects = map_objects(osm_map, sizes) if spec.get('map_objects', True) else []

    for i, entry in enumerate(spec.get('remove') or []):
        where = '%s: remove[%d]' % (name, i)
        objects.remove(_select(objects, _mapping(entry, where), where, osm_map))
    for i, entry in enumerate(spec.get('move') or []):
        where = '%s: move[%d]' % (name, i)
        entry = _mapping(entry, where)
        o = _select(objects, entry, where, osm_map)
        o.x = _float(entry, 'x', where)
        o.y = _float(entry, 'y', where)
        o.z = _float(entry, 'z', where, o.z)
        o.yaw = _float(entry, 'yaw', where, o.yaw)
        o.level = str(entry.get('level', o.level))
        if 'size' in entry:
            o.size = _size3(entry['size'], where)
        o.source = 'moved'
        o.room = _room_name(osm_map, o.x, o.y, o.level)
    ids = set(o.id for o in objects)
    for i, entry in enumerate(spec.get('add') or []):
        where = '%s: add[%d]' % (name, i)
        entry = _mapping(entry, where)
        label = str(entry.get('label') or '').strip()
        if not label:
            raise WorldError('%s: missing label' % where)
        oid = str(entry.get('id') or '%s_%d' % (label.replace(' ', '_'), i))
        if oid in ids:
            raise WorldError('%s: id %r is already used' % (where, oid))
        ids.add(oid)
        size = _size3(entry['size'], where) if 'size' in entry else default_size(label, sizes)
        level = str(entry.get('level', start.level))
        x, y = _float(entry, 'x', where), _float(entry, 'y', where)
        objects.append(WorldObject(oid, label, x, y, _float(entry, 'z', where, size[2] / 2.0), level, size,
                                   _float(entry, 'yaw', where, 0.0), 'added', _room_name(osm_map, x, y, level),
                                   label_color(label)))
    obstacles = []
    for i, entry in enumerate(spec.get('obstacles') or []):
        where = '%s: obstacles[%d]' % (name, i)
        entry = _mapping(entry, where)
        sx, sy, _ = _size3(entry.get('size', 0.5), where)
        obstacles.append(Obstacle(_float(entry, 'x', where), _float(entry, 'y', where), sx, sy,
                                  _float(entry, 'yaw', where, 0.0), str(entry.get('level', '') or '')))
    return World(map_path or getattr(osm_map, 'path', ''), osm_map, objects, obstacles, start, source)


def _mapping(entry, where):
    if not isinstance(entry, dict):
        raise WorldError('%s: expected a mapping, not %r' % (where, entry))
    return entry


def load_world(path: str = '', map_path: str = '') -> World:
    """Load a world file (``path``; '' = none: every mapped object in place, robot at the origin of the first
    level) on ``map_path`` (default: the file's ``map`` entry, relative to the world file)."""
    import yaml
    spec = {}   # type: Dict[str, Any]
    if path:
        try:
            with open(path) as f:
                spec = yaml.safe_load(f) or {}
        except OSError as exc:
            raise WorldError('%s: cannot read the world file: %s' % (path, exc.strerror or exc))
        except yaml.YAMLError as exc:
            raise WorldError('%s: not valid YAML: %s' % (path, exc))
        if not isinstance(spec, dict):
            raise WorldError('%s: a world file is a mapping (map, robot, add, move, remove, obstacles)' % path)
    if not map_path:
        if not spec.get('map'):
            raise WorldError('%s: no map: give the world file a `map:` entry or the node a ~osmag_file'
                             % (path or '<world>'))
        map_path = str(spec['map'])
        if not os.path.isabs(map_path):
            map_path = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), map_path))
    osm_map = load_map(map_path)
    return build_world(osm_map, spec, map_path, path)
