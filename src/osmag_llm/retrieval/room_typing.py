"""Room typing: P(type | room) from a room's name, usage tag, description, objects and viewpoint items together.

The offline retriever (:mod:`.backends.offline_embedding`) builds one :class:`RoomTypes` per map version; the
search executive's last-round sweep uses :func:`room_type_probabilities`.  Types are those of :mod:`.room_types`.

Evidence per room, each a distribution over the types:

- **named** (``osmAG:area_usage`` or the name contains a type synonym: ``1F restroom``, ``meeting_room``): one-hot;
- **described** (the earliest type synonym in the description: "A narrow pantry behind the kitchen" -> pantry):
  one-hot;
- **contents**: every object name and viewpoint item votes for the types whose typical phrases it resembles most
  (a softmax per item, temperature :data:`ITEM_TEMP`), averaged over the room's items;
- **description** and **name** embeddings against the type descriptions (softmax each).

``P = NAMED_SHARE * named + (1 - NAMED_SHARE) * soft`` for a named room, else ``P = soft``, where ``soft`` is the
weighted mean of the other distributions (weights :data:`W_DESCRIBED`, ``W_CONTENTS * n / (n + 3)`` for ``n``
items, :data:`W_DESC`, :data:`W_NAME`).  No evidence at all gives a uniform distribution.
"""
import re
from typing import Dict, List, Optional, Sequence

from . import room_types as RT

NAMED_SHARE = 0.8
W_DESCRIBED = 0.9
W_CONTENTS = 1.0
W_DESC = 0.5
W_NAME = 0.25
ITEM_TEMP = 0.04      # softmax temperature of an item's similarity to the types (cosine units)
SOFT_TEMP = 1.0 / 12.0
VERSION = "2"         # bump when the rules above change (part of the offline cache keys)


def named_type(usage: str, name: str, area_type: str = "") -> Optional[str]:
    """The type a usage tag or a name names (the longest synonym in either: usage ``lab`` + name ``robotics lab``
    -> robotics lab), else None."""
    syn = RT.synonym_index()
    srcs = [x for x in ((usage or "").replace("_", " ").lower(), (name or "").replace("_", " ").lower()) if x]
    for s in sorted(syn, key=lambda s: -len(s)):
        if any(re.search(r"(?<![a-z])" + re.escape(s) + r"(?![a-z])", src) for src in srcs):
            return syn[s]
    if area_type == "outside":
        return "outside"
    return None


def described_type(description: str) -> Optional[str]:
    """The type of the earliest type synonym in a description ("A staff kitchen with ..." -> kitchen)."""
    hit = described_phrase(description)
    return RT.synonym_index()[hit] if hit else None


def described_phrase(description: str) -> Optional[str]:
    """The earliest (longest at one place) type synonym in a description ("This is an electronics lab." ->
    "electronics lab")."""
    if not description:
        return None
    low = description.replace("_", " ").lower()
    best = None  # type: Optional[tuple]
    for s in RT.synonym_index():
        mo = re.search(r"(?<![a-z])" + re.escape(s) + r"s?(?![a-z])", low)
        if mo and (best is None or (mo.start(), -len(s)) < best[:2]):
            best = (mo.start(), -len(s), s)
    return best[2] if best else None


def _softmax(np, x, temp: float):
    e = np.exp((x - x.max(axis=-1, keepdims=True)) / temp)
    return e / e.sum(axis=-1, keepdims=True)


class RoomTypes:
    """``P[r, t]`` for the rooms of a map; ``types`` in :func:`room_types.type_names` order."""

    def __init__(self, np, rooms: Sequence, vecs, name_rows: Sequence[int], desc_rows: Sequence[int],
                 item_rows: Sequence[Sequence[int]], type_desc_rows: Sequence[int],
                 type_phrase_rows: Sequence[Sequence[int]]):
        self.types = RT.type_names()
        T = len(self.types)
        tdesc = vecs[list(type_desc_rows)]                                   # [T, d]
        P = np.zeros((len(rooms), T), dtype=np.float32)
        self.named = []  # type: List[Optional[str]]
        self.described_phrase = []  # type: List[Optional[str]]
        self.evidence = []  # type: List[Dict[str, object]]
        phrase_rows = [r for rows in type_phrase_rows for r in rows]
        phrase_type = np.array([t for t, rows in enumerate(type_phrase_rows) for _ in rows], dtype=np.int64)
        pvec = vecs[phrase_rows]                                             # [phrases, d]
        for i, a in enumerate(rooms):
            named = named_type(a.usage, a.name, a.area_type)
            phrase = described_phrase(a.description)
            described = RT.synonym_index()[phrase] if phrase else None
            self.named.append(named)
            self.described_phrase.append(phrase)
            parts = []  # (weight, distribution)
            if described is not None:
                d = np.zeros(T, dtype=np.float32)
                d[self.types.index(described)] = 1.0
                parts.append((W_DESCRIBED, d))
            items = list(item_rows[i])
            if items:
                sims = vecs[items] @ pvec.T                                  # [items, phrases]
                per_type = np.full((len(items), T), -1.0, dtype=np.float32)
                for t in range(T):
                    cols = phrase_type == t
                    if cols.any():
                        per_type[:, t] = sims[:, cols].max(axis=1)
                dist = _softmax(np, per_type, ITEM_TEMP).mean(axis=0)
                n = len(items)
                parts.append((W_CONTENTS * n / (n + 3.0), dist))
            if desc_rows[i] >= 0:
                parts.append((W_DESC, _softmax(np, tdesc @ vecs[desc_rows[i]], SOFT_TEMP)))
            if name_rows[i] >= 0:
                parts.append((W_NAME, _softmax(np, tdesc @ vecs[name_rows[i]], SOFT_TEMP)))
            if parts:
                soft = sum(w * d for w, d in parts) / sum(w for w, _ in parts)
            else:
                soft = np.full(T, 1.0 / T, dtype=np.float32)
            if named is not None:
                hard = np.zeros(T, dtype=np.float32)
                hard[self.types.index(named)] = 1.0
                P[i] = NAMED_SHARE * hard + (1.0 - NAMED_SHARE) * soft
            else:
                P[i] = soft
            self.evidence.append({"named": named, "described": described, "items": len(items)})
        self.P = P

    def top(self, i: int, k: int = 3) -> List[tuple]:
        """``[(type, p), ...]`` of room ``i``, most likely first."""
        row = self.P[i]
        order = sorted(range(len(self.types)), key=lambda t: -float(row[t]))[:k]
        return [(self.types[t], float(row[t])) for t in order]


_SWEEP_CACHE = {}  # type: Dict[str, object]


def room_type_probabilities(map_or_path, query: str, model_dir: str = "", cache_dir: str = "") -> Dict[str, float]:
    """``{room stable id: p}`` for a query, ROS-free (needs the offline model, like the offline retriever).

    - the query names a room type ("mug in a kitchen", or a purpose phrasing's types): ``p = P(type | room)``
      (summed over the purpose's types, at most 1);
    - otherwise: how likely the object is in the room by type, ``p = sum_t P(t | room) * q(t | object)`` with
      ``q`` the softmax over the types of the object's plausibility (its similarity to the types' typical phrases).

    The retriever of a map is built once per map content and kept for later calls.
    """
    return _offline_of(map_or_path, model_dir, cache_dir).type_probabilities(query)


def most_likely_types(map_or_path, model_dir: str = "", cache_dir: str = "") -> Dict[str, str]:
    """``{room stable id: its most likely type}`` (the offline retriever's typing; kept per map like the above)."""
    off = _offline_of(map_or_path, model_dir, cache_dir)
    return {a.sid: off.room_type(a.sid) for a in off.rooms}


def _offline_of(map_or_path, model_dir: str, cache_dir: str):
    from ..map import load_map
    from .config import RetrievalConfig
    from .retriever import Retriever
    m = load_map(map_or_path) if isinstance(map_or_path, str) else map_or_path
    key = "%s|%s|%s" % (m.content_hash, model_dir, cache_dir)
    rt = _SWEEP_CACHE.get(key)
    if rt is None:
        rt = Retriever(m, RetrievalConfig(model_dir=model_dir, cache_dir=cache_dir or "none", response_cache=False))
        _SWEEP_CACHE.clear()
        _SWEEP_CACHE[key] = rt
    return rt.offline()  # type: ignore[attr-defined]
