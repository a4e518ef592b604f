"""The enrichment pipeline on an :class:`~osmag_llm.map.OsmagMap`: instances -> object nodes, keyframes -> viewpoint
nodes, rooms -> descriptions.  Edits go through :mod:`osmag_llm.map.editor` (every element kept); writing is atomic.

    report = enrich(m, instances, keyframes, alignment, vlm=None, summarizer=OfflineSummarizer())
    reloaded = write_result(m, "out.osm")          # or write_result(m, path, dry_run=True): validate only

Each node is placed in the smallest room (non-structure, non-outside area) containing it on its level (the level
of the input, or from the floor heights, else the room's); a node outside every room, on an unknown level, or
ambiguous between levels is skipped and listed in the report with the reason.  Re-running on an enriched map adds
nothing twice: an object with the same label already in the room within ``existing_radius_m``, or a viewpoint
within the keyframe spacing looking the same way, is skipped ("already in the map").
"""
import logging
import math
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from ..map import semantic_keys as K
from ..map.editor import add_semantic_node, set_area_tags
from ..map.loader import load_map_bytes
from ..map.model import OBJECT, VIEWPOINT, Area, OsmagMap
from ..map.xml_io import tree_to_bytes, write_atomic
from .instances import Instance, InstanceFilter, filter_instances, merge_duplicates
from .room_summary import OfflineSummarizer, RoomContents, Summarizer
from .scan_alignment import ScanAlignment, wrap_angle
from .viewpoints import Keyframe, VlmClient, parse_object_list, subsample

log = logging.getLogger("osmag_llm.enrichment")

DESCRIBE_MODES = ("touched", "missing", "all", "none")
# Skip categories: instance filters (structural, low_score, too_small, too_large, merged), placement (outside,
# ambiguous_level, unknown_level), re-runs (exists), keyframes (subsampled, no_vlm, vlm_error, bad_answer),
# rooms (empty).
QUIET_SKIPS = ("subsampled", "merged", "structural")      # expected; not printed as warnings by the CLI

Progress = Callable[[str], None]


@dataclass
class EnrichOptions:
    filter: InstanceFilter = field(default_factory=InstanceFilter)
    kf_min_dist_m: float = 0.5
    kf_min_angle_rad: float = math.radians(30.0)
    describe: str = "touched"           # touched (rooms that got nodes) | missing (no description yet) | all | none
    existing_radius_m: float = 0.3      # an object of the same label this close in the room: already in the map
    source: str = "mask3d"              # semantic_osmAG:source of object nodes

    def __post_init__(self) -> None:
        if self.describe not in DESCRIBE_MODES:
            raise ValueError("describe must be one of %s, got '%s'" % ("|".join(DESCRIBE_MODES), self.describe))


@dataclass
class Skipped:
    kind: str               # instance | keyframe | room
    what: str
    reason: str
    code: str = ""          # short category (see SKIP_CODES)

    def __str__(self) -> str:
        return "%s %s: %s" % (self.kind, self.what, self.reason)


@dataclass
class AddedNode:
    kind: str               # object | viewpoint
    osm_id: str
    label: str
    room: str               # room label
    level: str
    x: float
    y: float


@dataclass
class EnrichReport:
    added: List[AddedNode] = field(default_factory=list)
    skipped: List[Skipped] = field(default_factory=list)
    descriptions: "OrderedDict[str, str]" = field(default_factory=OrderedDict)
    warnings: List[str] = field(default_factory=list)
    out_path: str = ""
    dry_run: bool = False

    def per_room(self) -> "OrderedDict[str, Tuple[int, int]]":
        out = OrderedDict()  # type: OrderedDict
        for a in self.added:
            o, v = out.get(a.room, (0, 0))
            out[a.room] = (o + (a.kind == OBJECT), v + (a.kind == VIEWPOINT))
        return out

    def summary_lines(self) -> List[str]:
        n_obj = sum(1 for a in self.added if a.kind == OBJECT)
        lines = ["%s: %d object nodes, %d viewpoint nodes, %d room descriptions; %d skipped"
                 % ("would add (dry run)" if self.dry_run else "added", n_obj, len(self.added) - n_obj,
                    len(self.descriptions), len(self.skipped))]
        for room, (o, v) in self.per_room().items():
            lines.append("  %s: %d objects, %d viewpoints" % (room, o, v))
        for room, d in self.descriptions.items():
            lines.append("  description %s: %s" % (room, d))
        reasons = OrderedDict()  # type: OrderedDict
        for s in self.skipped:
            key = "%s %s" % (s.kind, s.code or "other")
            reasons[key] = reasons.get(key, 0) + 1
        if reasons:
            lines.append("  skipped: " + ", ".join("%s %d" % kv for kv in reasons.items()))
        if self.out_path:
            lines.append(("validated, not written: %s" if self.dry_run else "wrote %s") % self.out_path)
        return lines

    def to_dict(self) -> dict:
        return {"added": [a.__dict__ for a in self.added], "skipped": [s.__dict__ for s in self.skipped],
                "descriptions": dict(self.descriptions), "warnings": list(self.warnings),
                "per_room": {k: {"objects": v[0], "viewpoints": v[1]} for k, v in self.per_room().items()},
                "out": self.out_path, "dry_run": self.dry_run}


def is_room(a: Area) -> bool:
    return not a.is_structure and a.area_type != "outside"


def room_at(m: OsmagMap, x: float, y: float, level: Optional[str]) -> Tuple[Optional[Area], str]:
    """The smallest room containing (x, y) on ``level`` (any level when None).
    Returns (room, "") or (None, "code: why not")."""
    if level is not None and level not in m.levels():
        return None, "unknown_level: level '%s' is not in the map (levels: %s)" % (level, ", ".join(m.levels()))
    cands = [a for a in m.areas.values() if is_room(a) and (level is None or level in a.levels) and a.contains((x, y))]
    if not cands:
        structs = [a.name or a.id for a in m.areas.values()
                   if not is_room(a) and (level is None or level in a.levels) and a.contains((x, y))]
        where = " (inside %s only)" % ", ".join("'%s'" % s for s in structs) if structs else ""
        return None, "outside: outside every room%s at (%.2f, %.2f) m" % (where, x, y)
    if level is None:
        lvls = set(a.levels[0] for a in cands)
        if len(lvls) > 1:
            return None, ("ambiguous_level: rooms on levels %s contain (%.2f, %.2f) m: give --floor-heights or a "
                          "'level' per entry"
                          % (", ".join(sorted(lvls)), x, y))
    cands.sort(key=lambda a: (a.area_m2, a.id))
    return cands[0], ""


def _room_label(a: Area) -> str:
    return "'%s' (way %s)" % (a.name, a.id) if a.name else "way %s" % a.id


def _room_ref(m: OsmagMap, a: Area, level: str) -> str:
    """``osmAG:parent`` value: the room's name when it names one area on the level, else its way id."""
    if a.name and len([b for b in m.areas.values() if b.name == a.name and level in b.levels]) == 1:
        return a.name
    return a.id


def _node_level(room: Area, level: Optional[str]) -> str:
    return level if level is not None else room.levels[0]


def enrich(m: OsmagMap, instances: Sequence[Instance], keyframes: Sequence[Keyframe], alignment: ScanAlignment,
           vlm: Optional[VlmClient] = None, summarizer: Optional[Summarizer] = None,
           opts: Optional[EnrichOptions] = None, progress: Optional[Progress] = None) -> EnrichReport:
    """Edit ``m``'s XML tree (reload or :func:`write_result` afterwards).  Never raises on a single bad node."""
    opts = opts or EnrichOptions()
    summarizer = summarizer or OfflineSummarizer()
    say = progress or (lambda s: None)
    rep = EnrichReport()
    touched = OrderedDict()  # type: OrderedDict   # room id -> RoomContents additions (objects, observed)

    def skip(kind: str, what: str, reason: str, code: str = "") -> None:
        if not code:
            code, reason = reason.split(": ", 1)
        rep.skipped.append(Skipped(kind, what, reason, code))
        log.warning("skipped %s %s: %s", kind, what, reason)

    def touch(room: Area) -> RoomContents:
        if room.id not in touched:
            touched[room.id] = RoomContents(room.name, room.usage, room.level)
        return touched[room.id]

    # ---- object nodes ---------------------------------------------------------------------------------------
    kept, dropped = filter_instances(instances, opts.filter)
    for d in dropped:
        rep.skipped.append(Skipped("instance", d.what, d.reason, d.code))
    kept, absorbed = merge_duplicates(kept, opts.filter.merge_radius_m)
    for d in absorbed:
        rep.skipped.append(Skipped("instance", d.what, d.reason, d.code))
    if instances:
        say("instances: %d read, %d after filtering and merging" % (len(instances), len(kept)))
    for it in kept:
        what = "%s '%s'" % (it.id_text, it.label)
        x, y = alignment.xy(it.centroid[0], it.centroid[1])
        level = it.level if it.level is not None else alignment.level_of(it.centroid[2])
        room, why = room_at(m, x, y, level)
        if room is None:
            skip("instance", what, why)
            continue
        lv = _node_level(room, level)
        dup = [s for s in m.semantic_in(room.id) if s.kind == OBJECT and s.label.strip().lower() == it.label
               and math.hypot(s.x - x, s.y - y) < opts.existing_radius_m]
        if dup:
            skip("instance", what, "already in the map as %s in %s" % (dup[0].sid, _room_label(room)), "exists")
            continue
        extra = OrderedDict([(K.Z, "%.3f" % alignment.height_above_floor(it.centroid[2], level)),
                             (K.INSTANCE_ID, it.id_text), (K.SOURCE, opts.source),
                             (K.CONFIDENCE, "%.3f" % it.score)])
        nid = add_semantic_node(m, "object", it.label, x, y, lv, _room_ref(m, room, lv), extra)
        rep.added.append(AddedNode(OBJECT, nid, it.label, _room_label(room), lv, x, y))
        touch(room).objects.append(it.label)

    # ---- viewpoint nodes ------------------------------------------------------------------------------------
    kfs = subsample(keyframes, opts.kf_min_dist_m, opts.kf_min_angle_rad)
    for k in keyframes:
        if k not in kfs:
            rep.skipped.append(Skipped("keyframe", k.kid, "a kept keyframe has about the same view",
                                       "subsampled"))
    if keyframes:
        say("keyframes: %d read, %d after subsampling" % (len(keyframes), len(kfs)))
    for i, k in enumerate(kfs):
        x, y = alignment.xy(k.x, k.y)
        yaw = alignment.yaw(k.yaw)
        level = k.level if k.level is not None else alignment.level_of(k.z)
        room, why = room_at(m, x, y, level)
        if room is None:
            skip("keyframe", k.kid, why)
            continue
        lv = _node_level(room, level)
        near = [s for s in m.semantic_in(room.id) if s.kind == VIEWPOINT and s.yaw is not None
                and math.hypot(s.x - x, s.y - y) < opts.kf_min_dist_m
                and abs(wrap_angle(s.yaw - yaw)) < opts.kf_min_angle_rad]
        if near:
            skip("keyframe", k.kid, "already in the map as %s" % near[0].sid, "exists")
            continue
        if k.observed is not None:
            answer, source = k.observed, "keyframes"
        elif vlm is None:
            skip("keyframe", k.kid, "no VLM (--vlm none) and no 'observed' answer in the keyframes file",
                 "no_vlm")
            continue
        else:
            say("viewpoints: %d/%d: asking %s about %s" % (i + 1, len(kfs), vlm.name, k.kid))
            try:
                answer = vlm.observe(k.image)
            except Exception as e:  # noqa: BLE001 (ChatError, OSError, a broken client: one node, never the run)
                msg = " ".join(str(e).split())[:300] or type(e).__name__
                skip("keyframe", k.kid, "VLM failed: %s" % msg, "vlm_error")
                continue
            source = "vlm:%s" % vlm.name
        items = parse_object_list(answer)
        if not items:
            skip("keyframe", k.kid, "unusable VLM answer: %r" % (answer or "")[:100], "bad_answer")
            continue
        label = ", ".join(items)
        extra = OrderedDict([(K.YAW, "%.4f" % yaw), (K.Z, "%.3f" % alignment.height_above_floor(k.z, level)),
                             (K.SOURCE, source)])
        nid = add_semantic_node(m, "viewpoint", label, x, y, lv, _room_ref(m, room, lv), extra)
        rep.added.append(AddedNode(VIEWPOINT, nid, label, _room_label(room), lv, x, y))
        touch(room).observed.extend(items)

    # ---- room descriptions ----------------------------------------------------------------------------------
    if opts.describe != "none":
        if opts.describe == "touched":
            rooms = [m.areas[rid] for rid in touched]
        else:
            rooms = [a for a in m.areas.values() if is_room(a) and (a.id in touched or m.semantic_in(a.id))]
            if opts.describe == "missing":
                rooms = [a for a in rooms if not a.description]
        for j, a in enumerate(rooms):
            c = RoomContents(a.name, a.usage, a.level)
            for s in m.semantic_in(a.id):
                (c.objects if s.kind == OBJECT else c.observed).extend(s.observed if s.kind == VIEWPOINT else [s.label])
            new = touched.get(a.id)
            if new is not None:
                c.objects.extend(new.objects)
                c.observed.extend(new.observed)
            if not c.objects and not c.observed:
                rep.skipped.append(Skipped("room", _room_label(a), "nothing mapped in it to describe", "empty"))
                continue
            say("descriptions: %d/%d: %s" % (j + 1, len(rooms), _room_label(a)))
            text = summarizer.describe(c)
            if summarizer.last_warning:
                rep.warnings.append("%s: %s" % (_room_label(a), summarizer.last_warning))
                log.warning("%s: %s", _room_label(a), summarizer.last_warning)
            if not text:
                rep.skipped.append(Skipped("room", _room_label(a), "empty description", "empty"))
                continue
            set_area_tags(m, a.id, {K.DESCRIPTION: text})
            rep.descriptions[_room_label(a)] = text
    return rep


def write_result(m: OsmagMap, out_path: str, dry_run: bool = False) -> OsmagMap:
    """Serialise the edited tree, reload it (the result must be a valid map) and, unless ``dry_run``, write it
    atomically to ``out_path``.  Returns the reloaded map."""
    data = tree_to_bytes(m.tree)
    reloaded = load_map_bytes(data, out_path)
    if not dry_run:
        write_atomic(out_path, data, mode_from=m.path)
    return reloaded
