"""3D object instances (from LabelMaker / Mask3D, exported to a small JSON interchange file): read, filter, merge.

File format (docs/enrichment.md): a JSON list of instances, or an object ``{"instances": [...]}`` (other top-level
keys are ignored).  Each instance, in the **scan frame** (metres, z up):

``instance_id`` (int or str, required)
    the segmenter's instance id (kept as ``semantic_osmAG:instance_id``).
``label`` (str, required)
    the class / open-vocabulary label, e.g. ``"coffee machine"``.
``score`` (number 0..1, default 1.0)
    the segmenter's confidence.
``centroid`` ([x, y, z])
    the instance centre.  Required unless ``points`` is given (then the mean of the points).
``points`` (str)
    a point cloud of the instance: ``.npy`` (N x 3 float array, or N x >=3: the first three columns) or ``.ply``
    (ASCII or binary little/big endian, vertex properties ``x y z``); relative to the JSON file's folder.
``extent`` ([dx, dy, dz])
    axis-aligned size in metres (else computed from ``points``; without either the size filter does not apply).
``level`` (str)
    the osmAG level the instance is on (else derived from z and the floor heights, see :mod:`.scan_alignment`).

Filtering: score < ``min_score``; largest extent < ``min_size_m`` or > ``max_size_m``; structural labels (wall,
floor, ceiling, door, window by default).  Merging: instances with the same normalised label whose centroids are
closer than ``merge_radius_m`` (on the same level) become one, at the score-weighted mean centroid, with the highest
score and all instance ids (``"3+7"``).
"""
import json
import math
import os
import struct
from dataclasses import dataclass, field
from typing import Any, List, Optional, Sequence, Tuple

from .errors import EnrichInputError

DEFAULT_STRUCTURAL = ("wall", "floor", "ceiling", "door", "window")

Vec3 = Tuple[float, float, float]


@dataclass
class Instance:
    instance_id: str
    label: str
    score: float
    centroid: Vec3                          # scan frame
    extent: Optional[Vec3] = None           # axis-aligned size, m
    level: Optional[str] = None
    n_points: int = 0
    merged_ids: List[str] = field(default_factory=list)   # all instance ids after merging (first = instance_id)
    points_file: str = ""                   # the point cloud it was read from ("" when none)

    @property
    def size(self) -> Optional[float]:
        return max(self.extent) if self.extent is not None else None

    @property
    def id_text(self) -> str:
        return "+".join(self.merged_ids or [self.instance_id])


@dataclass
class InstanceFilter:
    min_score: float = 0.5
    min_size_m: float = 0.03
    max_size_m: float = 6.0                 # 0 = no upper bound
    merge_radius_m: float = 0.5             # 0 = no merging
    structural: Tuple[str, ...] = DEFAULT_STRUCTURAL


@dataclass
class Dropped:
    what: str                               # "7 'wall'"
    reason: str
    code: str = ""                          # structural | low_score | too_small | too_large | merged


def normalize_label(label: str) -> str:
    """Lower case, single spaces, ``_``/``-`` as spaces: ``"Coffee_Machine"`` -> ``"coffee machine"``."""
    return " ".join(label.replace("_", " ").replace("-", " ").lower().split())


# ---- reading ----------------------------------------------------------------------------------------------------
def _num(v: Any, path: str, entry: str, fld: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise EnrichInputError(path, "must be a number, got %s" % json.dumps(v)[:40], entry, fld)
    f = float(v)
    if not math.isfinite(f):
        raise EnrichInputError(path, "must be finite, got %r" % f, entry, fld)
    return f


def _vec3(v: Any, path: str, entry: str, fld: str) -> Vec3:
    if not isinstance(v, (list, tuple)) or len(v) != 3:
        raise EnrichInputError(path, "must be a list of 3 numbers [x, y, z], got %s" % json.dumps(v)[:60], entry, fld)
    x, y, z = (_num(c, path, entry, fld) for c in v)
    return (x, y, z)


def read_json(path: str, what: str) -> Any:
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise EnrichInputError(path, "cannot read the %s file: %s" % (what, e.strerror or e))
    try:
        return json.loads(data.decode("utf-8"))
    except UnicodeDecodeError:
        raise EnrichInputError(path, "not UTF-8 text (expected a JSON %s file)" % what)
    except ValueError as e:
        raise EnrichInputError(path, "not valid JSON: %s" % e)


def read_instances(path: str) -> List[Instance]:
    """Parse an instances file (format above).  Raises :class:`EnrichInputError` naming file, entry and field."""
    doc = read_json(path, "instances")
    items = doc.get("instances") if isinstance(doc, dict) else doc
    if not isinstance(items, list):
        raise EnrichInputError(path, "expected a JSON list of instances or {\"instances\": [...]}")
    base = os.path.dirname(os.path.abspath(path))
    out = []  # type: List[Instance]
    seen = set()
    for i, it in enumerate(items):
        entry = "instance #%d" % i
        if not isinstance(it, dict):
            raise EnrichInputError(path, "must be an object {label, score, centroid | points, instance_id}", entry)
        if "instance_id" not in it or isinstance(it["instance_id"], (dict, list, bool)) or it["instance_id"] is None:
            raise EnrichInputError(path, "missing or not an int/str", entry, "instance_id")
        iid = str(it["instance_id"]).strip()
        entry = "instance #%d (instance_id %s)" % (i, iid)
        if not iid:
            raise EnrichInputError(path, "empty", entry, "instance_id")
        if iid in seen:
            raise EnrichInputError(path, "duplicate instance_id", entry, "instance_id")
        seen.add(iid)
        label = it.get("label")
        if not isinstance(label, str) or not normalize_label(label):
            raise EnrichInputError(path, "missing or not a non-empty string", entry, "label")
        score = _num(it.get("score", 1.0), path, entry, "score")
        if not 0.0 <= score <= 1.0:
            raise EnrichInputError(path, "must be in 0..1, got %g" % score, entry, "score")
        extent = _vec3(it["extent"], path, entry, "extent") if it.get("extent") is not None else None
        if extent is not None and min(extent) < 0:
            raise EnrichInputError(path, "must be >= 0", entry, "extent")
        centroid = _vec3(it["centroid"], path, entry, "centroid") if it.get("centroid") is not None else None
        n_points = 0
        ppath = ""
        if it.get("points") is not None:
            if not isinstance(it["points"], str) or not it["points"].strip():
                raise EnrichInputError(path, "must be a file name (.npy or .ply)", entry, "points")
            ppath = os.path.join(base, it["points"])
            pts = read_points(ppath, path, entry)
            n_points = len(pts)
            if centroid is None:
                centroid = tuple(sum(p[k] for p in pts) / n_points for k in range(3))  # type: ignore[assignment]
            if extent is None:
                extent = tuple(max(p[k] for p in pts) - min(p[k] for p in pts) for k in range(3))  # type: ignore
        if centroid is None:
            raise EnrichInputError(path, "missing (give 'centroid' [x, y, z] or a 'points' file)", entry, "centroid")
        level = it.get("level")
        if level is not None:
            if isinstance(level, bool) or not isinstance(level, (str, int, float)) or not str(level).strip():
                raise EnrichInputError(path, "must be a level string such as \"1\"", entry, "level")
            level = str(level).strip()
        out.append(Instance(iid, normalize_label(label), score, centroid, extent, level, n_points, [iid], ppath))
    return out


def read_points(ppath: str, json_path: str = "", entry: str = "") -> List[Vec3]:
    """Points of a ``.npy`` or ``.ply`` file as (x, y, z) tuples (non-finite points dropped)."""
    where = json_path or ppath
    low = ppath.lower()
    try:
        if low.endswith(".npy"):
            pts = _read_npy(ppath)
        elif low.endswith(".ply"):
            pts = _read_ply(ppath)
        else:
            raise EnrichInputError(where, "'%s': unknown point file type (use .npy or .ply)" % ppath, entry, "points")
    except OSError as e:
        raise EnrichInputError(where, "cannot read '%s': %s" % (ppath, e.strerror or e), entry, "points")
    except (ValueError, struct.error) as e:
        if isinstance(e, EnrichInputError):
            raise
        raise EnrichInputError(where, "'%s': %s" % (ppath, e), entry, "points")
    pts = [p for p in pts if all(math.isfinite(c) for c in p)]
    if not pts:
        raise EnrichInputError(where, "'%s' holds no finite points" % ppath, entry, "points")
    return pts


def _read_npy(path: str) -> List[Vec3]:
    import numpy as np
    a = np.load(path, allow_pickle=False)
    if a.ndim != 2 or a.shape[1] < 3:
        raise ValueError("expected an N x 3 array, got shape %s" % (a.shape,))
    return [(float(r[0]), float(r[1]), float(r[2])) for r in np.asarray(a[:, :3], dtype=float)]


_PLY_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h", "ushort": "H",
              "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I", "float": "f", "float32": "f",
              "double": "d", "float64": "d"}


def _read_ply(path: str) -> List[Vec3]:
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise ValueError("not a PLY file (no 'ply' ... 'end_header' header)")
    nl = data.find(b"\n", end)
    header = data[:end].decode("ascii", "replace").splitlines()
    body = data[nl + 1:] if nl >= 0 else b""
    fmt = ""
    elements = []  # type: List[list]   # [name, count, [(prop, type)]]
    for ln in header:
        w = ln.split()
        if not w:
            continue
        if w[0] == "format":
            fmt = w[1] if len(w) > 1 else ""
        elif w[0] == "element" and len(w) >= 3:
            elements.append([w[1], int(w[2]), []])
        elif w[0] == "property" and elements:
            if len(w) >= 2 and w[1] == "list":
                elements[-1][2].append((w[-1], "list"))
            elif len(w) >= 3:
                elements[-1][2].append((w[2], w[1]))
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise ValueError("unsupported PLY format '%s'" % fmt)
    if not elements or elements[0][0] != "vertex":
        raise ValueError("the first PLY element must be 'vertex'")
    _, count, props = elements[0]
    names = [p[0] for p in props]
    for k in ("x", "y", "z"):
        if k not in names:
            raise ValueError("PLY vertex has no property '%s'" % k)
    if any(t == "list" or t not in _PLY_TYPES for _, t in props):
        raise ValueError("PLY vertex properties must be scalars (%s)" % ", ".join(t for _, t in props))
    ix, iy, iz = names.index("x"), names.index("y"), names.index("z")
    pts = []  # type: List[Vec3]
    if fmt == "ascii":
        lines = body.decode("ascii", "replace").splitlines()
        if len(lines) < count:
            raise ValueError("PLY has %d vertex lines, header says %d" % (len(lines), count))
        for ln in lines[:count]:
            v = ln.split()
            pts.append((float(v[ix]), float(v[iy]), float(v[iz])))
    else:
        st = struct.Struct(("<" if fmt == "binary_little_endian" else ">") + "".join(_PLY_TYPES[t] for _, t in props))
        if len(body) < st.size * count:
            raise ValueError("PLY body too short for %d vertices" % count)
        for k in range(count):
            v = st.unpack_from(body, k * st.size)
            pts.append((float(v[ix]), float(v[iy]), float(v[iz])))
    return pts


# ---- filtering and merging --------------------------------------------------------------------------------------
def filter_instances(insts: Sequence[Instance], flt: InstanceFilter) -> Tuple[List[Instance], List[Dropped]]:
    """Drop low scores, too small / too large instances and structural labels.  Returns (kept, dropped)."""
    structural = set(normalize_label(s) for s in flt.structural)
    kept, dropped = [], []  # type: Tuple[List[Instance], List[Dropped]]
    for it in insts:
        what = "%s '%s'" % (it.instance_id, it.label)
        if it.label in structural:
            dropped.append(Dropped(what, "structural label", "structural"))
        elif it.score < flt.min_score:
            dropped.append(Dropped(what, "score %.2f < %.2f" % (it.score, flt.min_score), "low_score"))
        elif it.size is not None and it.size < flt.min_size_m:
            dropped.append(Dropped(what, "size %.3f m < %.3f m" % (it.size, flt.min_size_m), "too_small"))
        elif it.size is not None and flt.max_size_m > 0 and it.size > flt.max_size_m:
            dropped.append(Dropped(what, "size %.2f m > %.2f m" % (it.size, flt.max_size_m), "too_large"))
        else:
            kept.append(it)
    return kept, dropped


def merge_duplicates(insts: Sequence[Instance], radius_m: float) -> Tuple[List[Instance], List[Dropped]]:
    """Merge same-label instances closer than ``radius_m`` (3D, same level); greedy in descending score order.
    Returns (merged instances in input order of their best member, one Dropped per absorbed instance)."""
    if radius_m <= 0:
        return list(insts), []
    order = sorted(range(len(insts)), key=lambda i: (-insts[i].score, i))
    groups = []  # type: List[List[int]]
    for i in order:
        a = insts[i]
        for g in groups:
            b = insts[g[0]]
            if b.label == a.label and b.level == a.level and _dist(a.centroid, b.centroid) < radius_m:
                g.append(i)
                break
        else:
            groups.append([i])
    out, absorbed = [], []  # type: Tuple[List[Instance], List[Dropped]]
    for g in sorted(groups, key=lambda g: g[0]):
        best = insts[g[0]]
        if len(g) == 1:
            out.append(best)
            continue
        w = [max(insts[i].score, 1e-6) for i in g]
        sw = sum(w)
        c = tuple(sum(wi * insts[i].centroid[k] for wi, i in zip(w, g)) / sw for k in range(3))
        ext = None
        if all(insts[i].extent is not None for i in g):
            ext = tuple(max(insts[i].extent[k] for i in g) for k in range(3))  # type: ignore[index]
        ids = [insts[i].instance_id for i in g]
        out.append(Instance(best.instance_id, best.label, best.score, c, ext, best.level,  # type: ignore[arg-type]
                            sum(insts[i].n_points for i in g), ids))
        for i in g[1:]:
            absorbed.append(Dropped("%s '%s'" % (insts[i].instance_id, insts[i].label),
                                    "merged into instance %s (closer than %.2f m)" % (best.instance_id, radius_m),
                                    "merged"))
    return out, absorbed


def _dist(a: Vec3, b: Vec3) -> float:
    return math.sqrt(sum((a[k] - b[k]) ** 2 for k in range(3)))
