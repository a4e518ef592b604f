"""Offline embedded retriever: all-MiniLM-L6-v2 sentence embeddings, hierarchical node + room scoring, query
constraints and room-type priors.  No network; the default backend and the LLM's fallback.

Per map (once per map version; embeddings cached on disk keyed by the map's content hash + the model):

- every object node's name, and **every item of every viewpoint list separately** (a mean-pooled list loses to
  look-alike single objects);
- each room's name (+ type) and its description, whole and split into clauses;
- each room's **type**, inferred from its usage tag and name (synonym table) and from its description and
  contents (embedding similarity to the room-type prototypes of :mod:`..room_types`) as a distribution
  ``P(type | room)``.

Per query (:meth:`OfflineRetriever.retrieve`):

1. parse the query (:mod:`..query`): floor/level -> hard filter of rooms and nodes; a room phrase ("in the
   kitchen") matched against room names (exact 1.0, containment 0.9), room types (0.85) and by embedding
   (cosine >= ``room_phrase_min_sim``) -> those rooms are ranked first; the rest is the object text;
2. node score ``s(n) = cos(object, text) + lexical_weight * lexical(object, text)`` (max over a viewpoint's
   items; lexical = share of words in common when one text's words contain the other's);
3. room score ``R = max_n s(n) + desc_weight * cos(object, description clauses) + prior_weight *
   sum_t P(t|room) * plaus(object, t) - transit_penalty * P(corridor/stairs/elevator/outside | room)``
   where ``plaus(object, t)`` is the best cosine of the object with type ``t``'s typical phrases (centred over types),
   so an object that is nowhere in the map goes to rooms of a plausible type;
4. the top ``max_rooms`` rooms, in each the top ``max_nodes_per_room`` nodes by ``s(n)`` (a room without nodes is
   returned as the room itself).
"""
import json
import logging
import os
import re
import tempfile
import time
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

from ...map.model import OBJECT
from .. import room_types as RT
from ..embedder import Embedder, texts_key
from ..mapindex import MapIndex, response_nodes, room_type_text
from ..floors import resolve_floor, resolve_robot_level, room_levels
from ..query import ParsedQuery, accept_room, parse_query, reject_rooms
from ..room_typing import VERSION as TYPING_VERSION, RoomTypes
from ..result import BAD_QUERY, NO_MATCH, SUCCESS, RetrievalResult

log = logging.getLogger("osmag_llm.retrieval")

ALGO_VERSION = "5"   # bump when extraction or scoring changes (part of the embedding and response cache keys)
_WORD = re.compile(r"[a-z0-9]+")


@dataclass
class OfflineParams:
    lexical_weight: float = 0.25
    desc_weight: float = 0.35
    prior_weight: float = 1.6
    transit_penalty: float = 0.15
    room_phrase_min_sim: float = 0.6
    room_boost: float = 2.0        # added to rooms named by the query (times the match weight)
    viewpoint_discount: float = 0.05   # a viewpoint item (VLM list) counts a little less than an object node
    gate_low: float = 0.75         # best node score at or below which description + prior weigh fully ...
    gate_high: float = 0.95        # ... and at or above which they weigh gate_floor of that
    gate_floor: float = 0.25
    described_weight: float = 0.5  # match weight of rooms whose description names the query's room subtype
    room_type_weight: float = 0.6  # times log(P(type|room) / max over rooms) for a room type named by the query
    type_note_below: float = 0.35  # a named room type that no room has with at least this probability -> a note
    purpose_weight: float = 0.4    # times P(purpose types | room) for a purpose phrasing ("I want to toast ...")
    specificity_weight: float = 0.03   # malus of a viewpoint listing the object late or among many items
    searched_penalty: float = 1.5  # malus of rooms already searched (searched_room_ids)
    level_bonus: float = 0.3       # bonus of rooms on the robot's level (when the query names no floor)
    kin_min_score: float = 1.0     # node score at or above which a node is taken to be the object itself ...
    kin_weight: float = 0.5        # ... and rooms of the types of those nodes' rooms gain this times P(same type)
    kin_share: float = 0.5         # the sweep's type distribution: this share from those rooms' types


def _stem(w: str) -> str:
    if len(w) > 4 and w.endswith("ies"):
        return w[:-3] + "y"
    if len(w) > 4 and (w.endswith("ches") or w.endswith("shes") or w.endswith("xes") or w.endswith("sses")):
        return w[:-2]
    if len(w) > 3 and w.endswith("s") and not w.endswith("ss"):
        return w[:-1]
    return w


def words(text: str) -> Tuple[str, ...]:
    return tuple(_stem(w) for w in _WORD.findall(text.lower()))


def _clauses(desc: str) -> List[str]:
    parts = re.split(r"[.;:!?]+|,\s*|\s+and\s+|\s+with\s+", desc)
    out = []
    for p in parts:
        p = " ".join(p.split())
        if len(p) >= 3 and p.lower() not in out:
            out.append(p)
    return out


class OfflineRetriever:
    """Build once per map (embeds the map or loads the cache), then call :meth:`retrieve` per query."""

    name = "offline"

    def __init__(self, ix: MapIndex, embedder: Embedder, cache_dir: Optional[str] = None,
                 params: Optional[OfflineParams] = None):
        import numpy as np
        self._np = np
        self.ix = ix
        self.emb = embedder
        self.p = params or OfflineParams()
        self.cache_dir = cache_dir
        self.cache_hit = False
        t0 = time.monotonic()
        self._collect()
        self._embed_all()
        self._infer_types()
        self.build_s = time.monotonic() - t0

    # ---- preparation -------------------------------------------------------------------------------------------
    def _collect(self) -> None:
        ix = self.ix
        texts = []  # type: List[str]
        row = {}  # type: Dict[str, int]

        def rid(t: str) -> int:
            t = " ".join(t.split())
            r = row.get(t)
            if r is None:
                r = row[t] = len(texts)
                texts.append(t)
            return r

        self.rooms = ix.rooms_sorted()
        self.room_pos = {a.sid: i for i, a in enumerate(self.rooms)}
        self.nodes = []  # list of SemanticNode
        node_rows = []  # type: List[List[int]]
        node_room = []  # type: List[int]
        row_miss = []  # type: List[float]   per node row: a viewpoint's item a search from it did not see
        from ...map.observations import ITEM_MISS_PENALTY, missed_items
        for ri, a in enumerate(self.rooms):
            for s in ix.nodes_in(a):
                items = [t for t in ([s.label] if s.kind == OBJECT else (list(s.observed) or [s.label])) if t.strip()]
                if not items:
                    continue
                gone = set(missed_items(s.tags)) if s.kind != OBJECT else set()
                self.nodes.append(s)
                node_rows.append([rid(t) for t in items])
                row_miss.extend(-ITEM_MISS_PENALTY if t in gone else 0.0 for t in items)
                node_room.append(ri)
        room_rows = []  # type: List[List[int]]
        self.room_name_row = []  # type: List[int]
        self.room_desc_row = []  # type: List[int]
        self.room_item_rows = []  # type: List[List[int]]
        for a in self.rooms:
            t = room_type_text(a)
            name_text = a.name if not t or t.lower() == a.name.lower() else "%s (%s)" % (a.name, t)
            self.room_name_row.append(rid(name_text or t or "room"))
            rows = [rid(c) for c in _clauses(a.description)] if a.description else []
            if a.description:
                rows.append(rid(a.description))
            room_rows.append(rows)
            self.room_desc_row.append(rid(a.description) if a.description else -1)
            items = []  # type: List[int]
            for s in ix.nodes_in(a):
                for it in ([s.label] if s.kind == OBJECT else s.observed):
                    if it.strip():
                        r = rid(it)
                        if r not in items:
                            items.append(r)
            self.room_item_rows.append(items)
        # room-type prototypes
        self.types = RT.type_names()
        self.type_rows = []  # type: List[List[int]]
        self.type_desc_row = []  # type: List[int]
        for t in self.types:
            self.type_rows.append([rid(x) for x in RT.type_phrases(t)])
            self.type_desc_row.append(rid(RT.type_description(t)))
        self.texts = texts
        self.node_rows = node_rows
        self.node_room = node_room
        self.room_rows = room_rows
        # lexical index over node texts: word -> rows
        self.text_words = [words(t) for t in texts]
        self.word_rows = {}  # type: Dict[str, List[int]]
        node_text_rows = sorted(set(r for rows in node_rows for r in rows))
        for r in node_text_rows:
            for w in set(self.text_words[r]):
                self.word_rows.setdefault(w, []).append(r)
        np = self._np
        # flattened node->row mapping for vectorised max
        flat = [r for rows in node_rows for r in rows]
        self._node_flat = np.array(flat, dtype=np.int64)
        self._row_missed = np.array(row_miss, dtype=np.float32) if any(row_miss) else None
        starts = []
        k = 0
        for rows in node_rows:
            starts.append(k)
            k += len(rows)
        self._node_starts = np.array(starts, dtype=np.int64)
        self._node_room = np.array(node_room, dtype=np.int64)
        self._node_len = np.array([len(rows) for rows in node_rows], dtype=np.float32)
        self._room_nodes = [np.nonzero(self._node_room == i)[0] for i in range(len(self.rooms))]
        drooms = [i for i, rows in enumerate(room_rows) if rows]
        self._desc_rooms = np.array(drooms, dtype=np.int64)
        self._desc_flat = np.array([r for i in drooms for r in room_rows[i]], dtype=np.int64)
        self._desc_starts = np.array(_starts([room_rows[i] for i in drooms]), dtype=np.int64)
        self._type_flat = np.array([r for rows in self.type_rows for r in rows], dtype=np.int64)
        self._type_starts = np.array(_starts(self.type_rows), dtype=np.int64)
        self._node_is_vp = np.array([s.kind != OBJECT for s in self.nodes], dtype=bool)
        self._node_vp_discount = np.array([0.0 if s.kind == OBJECT else self.p.viewpoint_discount
                                           for s in self.nodes], dtype=np.float32)
        from ...map.observations import observation_term   # E: searches' misses down, sightings up (executive.md)
        self._node_observed = np.array([observation_term(s.tags) for s in self.nodes], dtype=np.float32)

    def _cache_path(self) -> Optional[str]:
        if not self.cache_dir:
            return None
        h = (self.ix.map.content_hash or "nohash")[:16]
        return os.path.join(self.cache_dir, "embeddings", "%s-%s-a%s.%s-%s-%s.npz"
                            % (h, self.emb.key, ALGO_VERSION, TYPING_VERSION, RT.table_hash(), texts_key(self.texts)))

    def _embed_all(self) -> None:
        np = self._np
        path = self._cache_path()
        if path and os.path.isfile(path):
            try:
                with np.load(path, allow_pickle=False) as z:
                    vecs = z["vecs"]
                    texts = json.loads(str(z["texts"]))
                if texts == self.texts and vecs.shape == (len(self.texts), self.emb.dim):
                    self.vecs = vecs.astype(np.float32)
                    self.cache_hit = True
                    return
            except (OSError, ValueError, KeyError) as e:
                log.warning("offline retriever: ignoring unreadable embedding cache %s: %s", path, e)
        self.vecs = self.emb.encode(self.texts)
        if path:
            try:
                os.makedirs(os.path.dirname(path), exist_ok=True)
                fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), suffix=".npz.tmp")
                with os.fdopen(fd, "wb") as f:
                    np.savez(f, vecs=self.vecs, texts=np.array(json.dumps(self.texts)))
                os.replace(tmp, path)
            except OSError as e:
                log.warning("offline retriever: cannot write embedding cache %s: %s", path, e)

    def _infer_types(self) -> None:
        """``self.typing`` (:class:`~..room_typing.RoomTypes`), ``self.ptype``: [rooms, types] = P(type | room)."""
        np = self._np
        self.typing = RoomTypes(np, self.rooms, self.vecs, self.room_name_row, self.room_desc_row, self.room_item_rows,
                                self.type_desc_row, self.type_rows)
        self.ptype = P = self.typing.P
        self.room_type_named = self.typing.named
        self._kept_types = np.array([0.0 if t in RT.TRANSIT_TYPES else 1.0 for t in self.types], dtype=np.float32)
        self.transit = np.array([sum(P[i, self.types.index(t)] for t in RT.TRANSIT_TYPES)
                                 for i in range(len(self.rooms))], dtype=np.float32)
        self.room_levels = room_levels(self.ix)
        self._room_on = {}  # type: Dict[str, object]

    def room_type(self, room_sid: str) -> str:
        """The most likely type of a room."""
        i = self.room_pos[room_sid]
        return self.types[int(self.ptype[i].argmax())]

    # ---- query ------------------------------------------------------------------------------------------------
    def _lexical(self, qwords: Sequence[str]):
        """Per text row: share of words in common when one side's words contain the other's (0 otherwise)."""
        np = self._np
        lex = np.zeros(len(self.texts), dtype=np.float32)
        qs = set(qwords)
        if not qs:
            return lex
        cand = set()  # type: set
        for w in qs:
            cand.update(self.word_rows.get(w, ()))
        for r in cand:
            tw = set(self.text_words[r])
            if not tw:
                continue
            if tw <= qs:
                lex[r] = len(tw) / float(len(qs))
            elif qs <= tw:
                lex[r] = 0.9 * len(qs) / float(len(tw))
        return lex

    def _match_rooms(self, pq: ParsedQuery, notes: List[str]) -> Tuple[Dict[int, float], Optional[str]]:
        """Rooms the query's room phrase names: ``({room index: weight} for names, room type or None)``; accepts
        the phrase; a phrase naming nothing leaves the object text whole and, when it is no object either, a note."""
        np = self._np
        syn = RT.synonym_index()
        unmatched = []  # type: List[str]
        for start, phrase in pq.candidates:
            p = phrase.lower().strip()
            pw = " ".join(words(p))
            hits = {}  # type: Dict[int, float]
            ptype = syn.get(p) or syn.get(pw) or syn.get(" ".join(w for w in p.split() if w not in _DET))
            for i, a in enumerate(self.rooms):
                nm = (a.name or "").lower().strip()
                nw = " ".join(words(nm))
                if nm and (nm == p or nw == pw):
                    hits[i] = 1.0
                elif nw and (re.search(r"(?<![a-z0-9])" + re.escape(pw) + r"(?![a-z0-9])", nw)
                             or re.search(r"(?<![a-z0-9])" + re.escape(nw) + r"(?![a-z0-9])", pw)):
                    hits[i] = max(hits.get(i, 0.0), 0.9)
            if ptype is not None:
                accept_room(pq, start, phrase)
                key = p if p in syn else (pw if pw in syn else None)
                if key is not None:   # rooms whose description names the phrase ("an electronics lab", "an office")
                    for i, dp in enumerate(self.typing.described_phrase):
                        if dp == key and hits.get(i, 0.0) < self.p.described_weight:
                            hits[i] = self.p.described_weight
                col = self.ptype[:, self.types.index(ptype)]
                if float(col.max()) < self.p.type_note_below:
                    j = int(col.argmax())
                    notes.append("room type '%s' (from '%s'): no room is clearly of that type (most likely: %s %s, "
                                 "p=%.2f); ranked by type probability" % (ptype, phrase, self.rooms[j].name,
                                                                         self.rooms[j].sid, float(col[j])))
                return {i: w for i, w in hits.items() if w >= self.p.described_weight}, ptype
            if not hits:
                e = self.emb.encode_one(phrase)
                sims = self.vecs[self.room_name_row] @ e
                best = float(sims.max()) if len(sims) else 0.0
                if best >= self.p.room_phrase_min_sim:
                    for i in np.nonzero(sims >= max(self.p.room_phrase_min_sim, best - 0.05))[0]:
                        hits[int(i)] = 0.8 * float(sims[i]) / best
                elif not len(self._node_flat) or float((self.vecs[self._node_flat] @ e).max()) < 0.7:
                    unmatched.append((start, phrase))
            if hits:
                accept_room(pq, start, phrase)
                return hits, None
        reject_rooms(pq)
        for start, ph in unmatched[-1:]:   # a place that is no room and no object: out of the object text
            accept_room(pq, start, ph)
            pq.room_phrase = ""
            notes.append("room phrase '%s' matches no room name or room type; searched every room" % ph)
        return {}, None

    def resolve_level(self, pq: ParsedQuery, robot_level: str = "") -> Tuple[Optional[str], str]:
        """``(map level or None, note)`` of the floor the query names (:func:`..floors.resolve_floor`)."""
        return resolve_floor(self.room_levels, pq.level_text, pq.level_kind, robot_level)

    def _on_level(self, level: str):
        """(rooms on the level, nodes on the level) as boolean arrays (cached per level)."""
        np = self._np
        hit = self._room_on.get(level)
        if hit is None:
            hit = (np.array([self.ix.room_on(a, level) for a in self.rooms], dtype=bool),
                   np.array([_same(self.ix.node_level(s), level) for s in self.nodes], dtype=bool))
            self._room_on[level] = hit
        return hit

    def _purpose_types(self, pq: ParsedQuery):
        idx = [self.types.index(t) for t in pq.types if t in self.types]
        return self.ptype[:, idx].sum(axis=1).clip(0.0, 1.0) if idx else None

    # ---- score terms (named, documented in docs/retrieval.md; add new terms here) -------------------------------
    def room_terms(self, ctx: "QueryContext") -> Dict[str, object]:
        """Named additive terms of the room score (arrays over rooms).  Other parts add theirs here."""
        np = self._np
        p = self.p
        out = {}  # type: Dict[str, object]
        out["transit"] = -p.transit_penalty * self.transit
        for i, w in ctx.room_hits.items():
            out.setdefault("room_name", np.zeros(len(self.rooms), dtype=np.float32))
            out["room_name"][i] += p.room_boost * w  # type: ignore[index]
        if ctx.room_type is not None:
            col = self.ptype[:, self.types.index(ctx.room_type)]
            out["room_type"] = p.room_type_weight * np.log(np.maximum(col, 0.02) / max(float(col.max()), 0.02))
        if ctx.purpose_p is not None:
            out["purpose"] = p.purpose_weight * ctx.purpose_p
        if ctx.searched.any():
            out["searched"] = -p.searched_penalty * ctx.searched
        if ctx.robot_level is not None:
            out["robot_level"] = p.level_bonus * self._on_level(ctx.robot_level)[0]
        if ctx.kin is not None:
            out["kin"] = p.kin_weight * (self.ptype @ ctx.kin)
        return out

    def _kin(self, node_raw):
        """The type distribution of the rooms whose nodes are the object itself (score >= ``kin_min_score``,
        excluded and missed nodes included: a moved object's stale node says which kind of room holds such
        things in this building), or None when no node is.  Transit types are left out and the rest is not
        renormalised: a thing seen in a corridor says little about where such things are kept."""
        hit = node_raw >= self.p.kin_min_score
        if not hit.any():
            return None
        return self.ptype[self._node_room[hit]].mean(axis=0) * self._kept_types

    def node_terms(self, ctx: "QueryContext") -> Dict[str, object]:
        """Named additive terms of the node score (arrays over nodes)."""
        return {"viewpoint": -self._node_vp_discount,
                "specificity": -self.p.specificity_weight * self._node_spec(ctx),
                "observed": self._node_observed}

    def _node_spec(self, ctx: "QueryContext"):
        """Per viewpoint node, how unspecific its listing of the object is: 0.5 * (position of the best item in
        the list) / items + 0.5 * min(items, 20) / 20; 0 for object nodes."""
        np = self._np
        best = ctx.item_best            # row index (within the node) of the best item
        return np.where(self._node_is_vp, 0.5 * best / self._node_len + 0.5 * np.minimum(self._node_len, 20) / 20.0,
                        0.0).astype(np.float32)

    def retrieve(self, query: str, max_rooms: int = 3, max_nodes: int = 3, robot_level: str = "",
                 exclude: Sequence[str] = (), searched: Sequence[str] = ()) -> RetrievalResult:
        """Answer a query.  ``robot_level``: the robot's level (its rooms come first when the query names no
        floor); ``exclude``: node (or room) stable ids never to answer; ``searched``: room ids ranked lower."""
        from ..query import BadQuery
        np = self._np
        t0 = time.monotonic()
        res = RetrievalResult(query=query, backend=self.name, mode="offline")
        try:
            pq = parse_query(query)
        except BadQuery as e:
            res.outcome, res.message = BAD_QUERY, str(e)
            return res
        notes = []  # type: List[str]
        rlevel, note = resolve_robot_level(self.room_levels, robot_level)
        if note:
            notes.append(note)
        level, note = self.resolve_level(pq, rlevel or "")
        if note:
            notes.append(note)
        room_hits, room_type = self._match_rooms(pq, notes)
        obj = pq.object
        e = self.emb.encode_one(obj)
        sims = self.vecs @ e                                           # [texts]
        lex = self._lexical(words(obj))
        tscore = sims + self.p.lexical_weight * lex
        R = len(self.rooms)
        nN = len(self.nodes)
        ctx = QueryContext(pq=pq, level=level, robot_level=rlevel if level is None else None, room_hits=room_hits,
                           room_type=room_type, purpose_p=self._purpose_types(pq))
        # node scores: max over each node's rows (+ which item was best, for the specificity term)
        if nN:
            per_row = tscore[self._node_flat]
            node_raw = np.maximum.reduceat(per_row, self._node_starts)
            ctx.kin = self._kin(node_raw)     # before the item misses: a stale listing still says where it is kept
            if self._row_missed is not None:   # items missed from their viewpoint (observations): that row weighs less
                per_row = per_row + self._row_missed
                node_raw = np.maximum.reduceat(per_row, self._node_starts)
            is_best = per_row >= np.repeat(node_raw, self._node_len.astype(np.int64)) - 1e-6
            pos = np.arange(len(per_row)) - np.repeat(self._node_starts, self._node_len.astype(np.int64))
            ctx.item_best = np.minimum.reduceat(np.where(is_best, pos, 10 ** 6), self._node_starts).astype(np.float32)
            node_s = node_raw + sum(self.node_terms(ctx).values())
        else:
            node_s = np.zeros(0, dtype=np.float32)
        node_ok = np.ones(nN, dtype=bool)
        room_ok = np.ones(R, dtype=bool)
        if level is not None:
            room_ok, node_ok = (x.copy() for x in self._on_level(level))
        excl = set(x for x in exclude if x)
        searched_ids = set(x for x in searched if x) | set(x for x in excl if x in self.room_pos)
        if excl:
            node_ok &= np.array([s.sid not in excl for s in self.nodes], dtype=bool)
        ctx.searched = np.array([a.sid in searched_ids for a in self.rooms], dtype=np.float32)
        # room evidence
        node_max = np.full(R, -1.0, dtype=np.float32)
        if nN:
            masked = np.where(node_ok, node_s, -1.0).astype(np.float32)
            np.maximum.at(node_max, self._node_room, masked)
        has_nodes = node_max > -1.0
        # rooms without (usable) nodes: their name/description stand in for the node evidence
        desc = np.zeros(R, dtype=np.float32)
        if len(self._desc_flat):
            desc[self._desc_rooms] = np.maximum.reduceat(sims[self._desc_flat], self._desc_starts)
        name_s = sims[self.room_name_row]
        node_ev = np.where(has_nodes, node_max, np.maximum(desc, name_s) * 0.9)
        plaus = np.maximum.reduceat(sims[self._type_flat], self._type_starts)
        plaus = plaus - plaus.mean()
        prior = self.ptype @ plaus
        # the better some node matches the object, the less descriptions and priors matter
        best = float(node_max[room_ok].max()) if room_ok.any() else 0.0
        g = min(1.0, max(0.0, (best - self.p.gate_low) / max(1e-6, self.p.gate_high - self.p.gate_low)))
        gate = 1.0 - (1.0 - self.p.gate_floor) * g
        score = node_ev + gate * (self.p.desc_weight * desc + self.p.prior_weight * prior)
        for term in self.room_terms(ctx).values():
            score = score + term
        score = np.where(room_ok, score, -1e9)
        order = [int(i) for i in np.argsort(-score, kind="stable") if room_ok[int(i)]][:max(1, max_rooms)]
        if not order:
            res.outcome, res.message = NO_MATCH, "the map has no rooms"
            res.latency_s = time.monotonic() - t0
            return res
        if ctx.robot_level is not None:   # the chosen rooms on the robot's level first, then the others
            on = self._on_level(ctx.robot_level)[0]
            order = [i for i in order if on[i]] + [i for i in order if not on[i]]
        # nodes per room (the chosen rooms only): score, then stable id
        by_room = {}  # type: Dict[int, List[Tuple[float, int]]]
        for i in order:
            ks = self._room_nodes[i]
            by_room[i] = [(float(node_s[k]), int(k)) for k in ks[node_ok[ks]]]
        choices = []
        for i in order:
            lst = sorted(by_room.get(i, []), key=lambda t: (-round(t[0], 6), self.nodes[t[1]].sid))[:max(1, max_nodes)]
            choices.append((self.rooms[i].sid, [self.nodes[k].sid for _, k in lst]))
        res.nodes = response_nodes(self.ix, choices)
        res.reasoning = self._explain(pq, level, room_hits, room_type, order, by_room)
        res.notes = notes
        res.warnings = list(notes)
        res.outcome = SUCCESS
        res.latency_s = time.monotonic() - t0
        return res

    def type_probabilities(self, query: str) -> Dict[str, float]:
        """See :func:`..room_typing.room_type_probabilities`."""
        np = self._np
        pq = parse_query(query)
        _, ptype = self._match_rooms(pq, [])
        if ptype is not None:
            col = self.ptype[:, self.types.index(ptype)]
        elif pq.types:
            col = self._purpose_types(pq)
        else:
            sims = self.vecs @ self.emb.encode_one(pq.object)
            plaus = np.array([float(sims[rows].max()) for rows in self.type_rows], dtype=np.float32)
            q = np.exp((plaus - plaus.max()) / 0.05)
            q = q / q.sum()
            kin = None
            if len(self.nodes):
                tscore = sims + self.p.lexical_weight * self._lexical(words(pq.object))
                kin = self._kin(np.maximum.reduceat(tscore[self._node_flat], self._node_starts))
            if kin is not None:         # kin sums to the non-transit share of its rooms: q stays a distribution
                q = (1.0 - self.p.kin_share * float(kin.sum())) * q + self.p.kin_share * kin
            col = self.ptype @ q
        return {a.sid: float(col[i]) for i, a in enumerate(self.rooms)}

    def _explain(self, pq, level, room_hits, room_type, order, by_room) -> str:
        bits = ["offline: looked for '%s'" % pq.object]
        if pq.purpose is not None:
            bits.append("for '%s'" % pq.purpose.activity)
        if level is not None:
            bits.append("on level %s" % level)
        if room_hits:
            bits.append("in rooms named '%s'" % pq.room_phrase)
        if room_type is not None:
            bits.append("in rooms of type %s" % room_type)
        top = order[0]
        a = self.rooms[top]
        best = sorted(by_room.get(top, []), key=lambda t: -t[0])
        if best and best[0][0] >= 0.75:
            s = self.nodes[best[0][1]]
            what = "object node" if s.kind == OBJECT else "viewpoint"
            bits.append("best match %s %s in %s (%.2f)" % (what, s.sid, a.name, best[0][0]))
        else:
            bits.append("no close node match; %s ranked by description and room-type prior (%s)"
                        % (a.name, self.room_type(a.sid)))
        return "; ".join(bits)


@dataclass
class QueryContext:
    """What one query knows when the score terms are computed."""
    pq: ParsedQuery
    level: Optional[str] = None                  # the floor the query names (hard filter)
    robot_level: Optional[str] = None            # the robot's level when the query names no floor
    room_hits: Dict[int, float] = field(default_factory=dict)   # rooms named by the query -> match weight
    room_type: Optional[str] = None              # room type named by the query
    purpose_p: object = None                     # [rooms] P(purpose types | room), or None
    searched: object = None                      # [rooms] 1.0 for rooms already searched
    item_best: object = None                     # [nodes] index of the best-matching item in a node's list
    kin: object = None                           # [types] P(type) of the rooms holding the object (transit out)


_DET = {"the", "a", "an", "my", "our", "some", "any"}


def _starts(lists) -> List[int]:
    out, k = [], 0
    for x in lists:
        out.append(k)
        k += len(x)
    return out


def _num(lv: str) -> Optional[float]:
    try:
        return float(lv)
    except ValueError:
        return None


def _same(a: str, b: str) -> bool:
    from ...map.levels import same_level
    return same_level(a, b)
