"""Run a :class:`~osmag_llm.retrieval.Retriever` over a query set and score every answer.

    from osmag_llm.evaluation import evaluate_retrieval, load_queries
    rep = evaluate_retrieval(Retriever(map_path), load_queries(qfile), ks=(1, 3))
    rep.summary["static"]["first_room"]      # first-room accuracy of the static queries

A query whose retrieval does not succeed (BAD_QUERY, BACKEND_ERROR, NO_MATCH) counts as a miss (no rooms), and is
listed in ``errors``; per kind the summary also counts answers that came from the fallback and the invalid ids in an
LLM's raw answers.  The metrics are those of :mod:`.metrics`; a constrained query with a ``level`` needs the room
on that level.  The node-level hit is not defined for ``unmapped`` queries (no node can name the object) nor for
``relocated`` ones (no node names it where it is now) and is left out of their mean; for ``relocated`` queries
``stale_hit`` says whether the answer holds one of the query's ``stale`` nodes (it trusted the out-of-date map).
"""
import time
from typing import Any, Dict, List, Optional, Sequence

from . import metrics
from .queries import KINDS, Query

ALL = "all"


class QueryScore(object):
    """The score of one query: ``rank`` (first acceptable room, 1-based, or None), ``node_hit`` (None when not
    applicable), the rooms returned, the first node, outcome, backend, latency."""

    def __init__(self, q: Query, rooms: List[str], rank: Optional[int], node_hit: Optional[bool],
                 first_node: str = "", outcome: str = "SUCCESS", message: str = "", backend: str = "",
                 fallback_used: bool = False, latency_s: float = 0.0, invalid_ids: int = 0, tokens_in: int = 0,
                 tokens_out: int = 0):
        self.q = q
        self.rooms = rooms
        self.rank = rank
        self.node_hit = node_hit
        self.first_node = first_node
        self.outcome = outcome
        self.message = message
        self.backend = backend
        self.fallback_used = fallback_used
        self.latency_s = latency_s
        self.invalid_ids = invalid_ids   # ids in an LLM's raw answers not in the map / not in their room
        self.tokens_in = tokens_in       # the LLM server's usage (0: offline, or a cached answer)
        self.tokens_out = tokens_out
        self.stale_hit = None  # type: Optional[bool]

    @property
    def kind(self) -> str:
        return self.q.kind

    def to_dict(self) -> Dict[str, Any]:
        d = self.q.to_dict()
        d.update({"returned_rooms": self.rooms, "rank": self.rank, "node_hit": self.node_hit,
                  "first_node": self.first_node, "outcome": self.outcome, "message": self.message,
                  "backend": self.backend, "fallback_used": self.fallback_used,
                  "latency_s": round(self.latency_s, 6), "invalid_ids": self.invalid_ids,
                  "tokens_in": self.tokens_in, "tokens_out": self.tokens_out})
        if self.stale_hit is not None:
            d["stale_hit"] = self.stale_hit
        return d


def score_result(q: Query, res) -> QueryScore:
    """Score one :class:`~osmag_llm.retrieval.RetrievalResult` against its ground truth."""
    ranked = []  # type: List[tuple]
    seen = set()
    for n in res.nodes:
        if n.room_id not in seen:
            seen.add(n.room_id)
            ranked.append((n.room_name, n.level))
    ok = res.outcome == 0
    rank = metrics.first_acceptable_rank(ranked, q.room_specs, q.level) if ok else None
    hit = None  # type: Optional[bool]
    if q.kind not in ("unmapped", "relocated"):
        hit = ok and metrics.node_hit([(n.room_name, n.level, n.kind, n.label) for n in res.nodes], q.object,
                                      q.room_specs, q.level)
    first = ""
    if res.nodes:
        n = res.nodes[0]
        first = "%s: %s %s" % (n.room_name, n.kind, n.label if len(n.label) <= 60 else n.label[:57] + "...")
    sc = QueryScore(q, [r for r, _ in ranked], rank, hit, first, res.outcome_name, res.message, res.backend,
                    res.fallback_used, res.latency_s, getattr(res, "invalid_ids", 0), getattr(res, "tokens_in", 0),
                    getattr(res, "tokens_out", 0))
    if q.stale:
        sc.stale_hit = ok and any(n.node_id in q.stale for n in res.nodes)
    return sc


def summarise(scores: Sequence[QueryScore], ks: Sequence[int]) -> Dict[str, Dict[str, Any]]:
    """Per kind (in :data:`KINDS` order, only kinds present) and ``all``: n, first_room, success@k, mrr,
    node_hit (+ node_n, the queries it applies to), hits at rank 1 as a count."""
    groups = [(k, [s for s in scores if s.kind == k]) for k in KINDS]
    groups = [(k, g) for k, g in groups if g] + [(ALL, list(scores))]
    out = {}  # type: Dict[str, Dict[str, Any]]
    for name, g in groups:
        ranks = [s.rank for s in g]
        nh = [s.node_hit for s in g if s.node_hit is not None]
        row = {"n": len(g), "first_room": metrics.first_room_accuracy(ranks),
               "first_room_count": sum(1 for r in ranks if r == 1),
               "mrr": metrics.mean_reciprocal_rank(ranks),
               "node_n": len(nh), "node_hit": (sum(1.0 for h in nh if h) / len(nh)) if nh else None,
               "errors": sum(1 for s in g if s.outcome != "SUCCESS"),
               "fallbacks": sum(1 for s in g if s.fallback_used),
               "invalid_ids": sum(s.invalid_ids for s in g),
               "latency_mean_s": sum(s.latency_s for s in g) / len(g)}
        st = [s.stale_hit for s in g if s.stale_hit is not None]
        if st:
            row["stale_hit"] = sum(1.0 for h in st if h) / len(st)
        for k in ks:
            row["success@%d" % k] = metrics.success_at_k(ranks, k)
        out[name] = row
    return out


class RetrievalReport(object):
    def __init__(self, scores: List[QueryScore], ks: Sequence[int], meta: Optional[Dict[str, Any]] = None):
        self.scores = scores
        self.ks = list(ks)
        self.meta = dict(meta or {})
        self.summary = summarise(scores, self.ks)

    def misses(self) -> List[QueryScore]:
        return [s for s in self.scores if s.rank != 1]

    def to_dict(self) -> Dict[str, Any]:
        return {"meta": self.meta, "ks": self.ks, "summary": self.summary,
                "queries": [s.to_dict() for s in self.scores]}


def _check_ks(ks: Sequence[int]) -> List[int]:
    out = sorted(set(int(k) for k in ks))
    if not out or out[0] < 1:
        raise ValueError("--k values must be >= 1, got %s" % list(ks))
    return out


def evaluate_retrieval(retriever, queries: Sequence[Query], ks: Sequence[int] = (1, 3), max_rooms: int = 0,
                       meta: Optional[Dict[str, Any]] = None) -> RetrievalReport:
    """Ask ``retriever`` every query (``max_rooms`` 0 = its default) and score the answers.  success@k for k above
    the number of rooms an answer holds equals success@(that number)."""
    ks = _check_ks(ks)
    t0 = time.time()
    scores = [score_result(q, retriever.retrieve(q.query, max_rooms=max_rooms)) for q in queries]
    m = {"queries": len(queries), "wall_s": round(time.time() - t0, 3)}
    cfg = getattr(retriever, "cfg", None)
    if cfg is not None:
        m["backend"] = cfg.backend if cfg.backend == "offline" else "openai:%s@%s" % (cfg.chat.model,
                                                                                       cfg.chat.base_url)
    m.update(meta or {})
    return RetrievalReport(scores, ks, m)
