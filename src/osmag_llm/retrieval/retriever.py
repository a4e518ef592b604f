"""The retrieval orchestrator: query -> ranked response nodes, whatever the backend (ROS-free).

    from osmag_llm.retrieval import Retriever, RetrievalConfig
    r = Retriever("maps/demo_building.osm", RetrievalConfig(backend="offline"))
    res = r.retrieve("pillow in the lounge on floor 1")
    for n in res.nodes: print(n.rank, n.room_name, n.kind, n.node_id, n.label)

Flow of :meth:`Retriever.retrieve`: check the query (BAD_QUERY) -> response cache -> backend.  ``openai``: one- or
two-stage (``mode``; ``auto`` = two-stage when the one-stage prompt exceeds ``token_budget``), validated answers,
one retry; when it fails and ``fallback`` is on, the offline retriever answers and ``fallback_used`` /
``message`` say so.  Errors never raise: they come back as an outcome (BACKEND_ERROR, BAD_QUERY, NO_MATCH) with a
one-line message.  Constructing a Retriever raises :class:`~osmag_llm.map.MapError` for an unusable map and
:class:`~.config.ConfigError` / :class:`~.prompt.PromptError` for bad settings.
"""
import json
import logging
import threading
import time
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Union

from ..map import OsmagMap, load_map
from .cache import ResponseCache, cache_key
from .config import RetrievalConfig
from .embedder import Embedder, ModelDirError, default_model_dir
from .mapindex import MapIndex, response_nodes
from .prompt import PromptSet
from .query import BadQuery, normalise
from .result import BACKEND_ERROR, BAD_QUERY, MODES, NO_MATCH, SUCCESS, RetrievalResult

log = logging.getLogger("osmag_llm.retrieval")


class Retriever:
    def __init__(self, map_or_path: Union[str, OsmagMap], config: Optional[RetrievalConfig] = None):
        self.cfg = config or RetrievalConfig()
        self.cfg.check()
        self.map = load_map(map_or_path) if isinstance(map_or_path, str) else map_or_path
        self.ix = MapIndex(self.map)
        self.prompts = PromptSet.load(self.cfg.prompt_dir or None)
        self.cache = ResponseCache(self.cfg.resolved_cache_dir()) if self.cfg.response_cache else None
        self._offline = None
        self._offline_error = None  # type: Optional[str]
        self._llm = None
        self._lock = threading.Lock()
        self.model_dir = self.cfg.model_dir or default_model_dir()

    # ---- backends (built lazily: a cache hit needs neither) ----------------------------------------------------
    def offline(self):
        """The offline retriever (raises :class:`ModelDirError` when the model dir / runtime is unusable)."""
        with self._lock:
            if self._offline is None:
                if self._offline_error:
                    raise ModelDirError(self._offline_error)
                from .backends.offline_embedding import OfflineRetriever
                try:
                    emb = Embedder(self.model_dir)
                    self._offline = OfflineRetriever(self.ix, emb, self.cfg.resolved_cache_dir(), self.cfg.offline)
                except ModelDirError as e:
                    self._offline_error = str(e)
                    raise
                log.info("offline retriever ready: %d rooms, %d nodes, %d texts (%s, %.2f s)",
                         len(self._offline.rooms), len(self._offline.nodes), len(self._offline.texts),
                         "embedding cache hit" if self._offline.cache_hit else "embedded", self._offline.build_s)
            return self._offline

    def llm(self):
        with self._lock:
            if self._llm is None:
                from ..llm.openai_chat import OpenAIChat
                from .backends.openai_backend import OpenAIBackend
                self._llm = OpenAIBackend(self.ix, OpenAIChat(self.cfg.chat), self.prompts,
                                          self.cfg.max_output_tokens, self.cfg.constrain_ids)
            return self._llm

    def warm_up(self) -> None:
        """Build the offline retriever now (embeds the map or loads its cache) instead of at the first query."""
        self.offline()

    def backend_id(self) -> str:
        if self.cfg.backend == "offline":
            from . import room_types
            from .backends.offline_embedding import ALGO_VERSION
            o = self.cfg.offline
            return "offline:%s:a%s:%s:%s" % (self.model_dir, ALGO_VERSION, room_types.table_hash(),
                                             ",".join("%g" % v for v in vars(o).values()))
        c = self.cfg.chat
        return "openai:%s@%s:t%g:%s" % (c.model, c.base_url, c.temperature, c.response_format)

    # ---- the query ---------------------------------------------------------------------------------------------
    def retrieve(self, query: str, mode: str = "", max_rooms: int = 0, max_nodes: int = 0, robot_level: str = "",
                 exclude: Sequence[str] = (), searched: Sequence[str] = (),
                 timeout_s: float = 0.0) -> RetrievalResult:
        """Answer a query (``srv/RetrieveNodes.srv``): ``robot_level`` (its rooms first; a floor in the query wins),
        ``exclude`` (stable node ids never answered), ``searched`` (room ids ranked lower), ``timeout_s`` (whole
        request; 0 = ``request_timeout_s``; the LLM gets it less ``fallback_reserve_s``)."""
        t0 = time.monotonic()
        max_rooms = int(max_rooms or self.cfg.max_rooms)
        max_nodes = int(max_nodes or self.cfg.max_nodes_per_room)
        res = RetrievalResult(query=query if isinstance(query, str) else "")
        try:
            q = normalise(query)
        except BadQuery as e:
            return _bad(res, str(e), t0)
        mode = (mode or self.cfg.mode).strip()
        if mode not in MODES:
            return _bad(res, "mode must be one of %s (or empty for the default), got '%s'" % ("|".join(MODES), mode),
                        t0)
        if not 1 <= max_rooms <= 50 or not 1 <= max_nodes <= 50:
            return _bad(res, "max_rooms and max_nodes_per_room must be in 1..50 (0 = default)", t0)
        try:
            timeout = float(timeout_s or 0.0)
        except (TypeError, ValueError):
            return _bad(res, "timeout_s must be a number, got %r" % (timeout_s,), t0)
        if timeout != timeout or timeout in (float("inf"), float("-inf")) or timeout < 0:
            return _bad(res, "timeout_s must be finite and >= 0 (0 = the default), got %r" % timeout, t0)
        timeout = timeout or self.cfg.request_timeout_s
        ctx = _Ctx(robot_level=str(robot_level or "").strip(), exclude=_ids(exclude), searched=_ids(searched),
                   deadline=t0 + timeout)
        key = None
        if self.cache is not None:
            extra = json.dumps([ctx.robot_level, sorted(ctx.exclude), sorted(ctx.searched)])
            key = cache_key(q, self.map.content_hash, self.backend_id(), self.prompts.version,
                            (mode if self.cfg.backend != "offline" else "offline") + "|" + extra, max_rooms, max_nodes)
            hit = self.cache.get(key, self.ix)  # validated against the map like a fresh answer
            if hit is not None:
                hit.cached = True
                hit.tokens_in = hit.tokens_out = 0
                hit.latency_s = time.monotonic() - t0
                hit.message = (hit.message + "; " if hit.message else "") + "cached answer"
                return hit
        if self.cfg.backend == "offline":
            res = self._offline_answer(q, max_rooms, max_nodes, ctx)
        else:
            res = self._llm_answer(q, mode, max_rooms, max_nodes, ctx)
        res.query = q
        res.latency_s = time.monotonic() - t0
        if key is not None and self.cache is not None:
            self.cache.put(key, res)
        return res

    def room_type_probabilities(self, query: str) -> Dict[str, float]:
        """``{room id: p}``: see :func:`~.room_typing.room_type_probabilities` (needs the offline model)."""
        return self.offline().type_probabilities(query)

    def _offline_answer(self, q: str, max_rooms: int, max_nodes: int, ctx: "_Ctx") -> RetrievalResult:
        try:
            off = self.offline()
        except ModelDirError as e:
            return RetrievalResult(query=q, backend="offline", outcome=BACKEND_ERROR,
                                   message="offline retriever unavailable: %s" % e)
        r = off.retrieve(q, max_rooms, max_nodes, robot_level=ctx.robot_level, exclude=ctx.exclude,
                         searched=ctx.searched)
        if r.outcome == SUCCESS and not r.message:
            r.message = "; ".join(r.warnings)
        return r

    def _llm_answer(self, q: str, mode: str, max_rooms: int, max_nodes: int, ctx: "_Ctx") -> RetrievalResult:
        from .backends.openai_backend import LLMFailed
        from .two_stage import choose_mode, two_stage
        be = self.llm()
        res = RetrievalResult(query=q, backend=be.name)
        llm_deadline = ctx.deadline - (self.cfg.fallback_reserve_s if self.cfg.fallback else 0.0)
        if llm_deadline - time.monotonic() < 0.1:
            return self._fallback(res, q, "no time for the LLM within timeout_s (%.1f s kept for the offline "
                                  "fallback)" % self.cfg.fallback_reserve_s, max_rooms, max_nodes, ctx)
        try:
            used, counted = choose_mode(be, mode, q, max_rooms, max_nodes, self.cfg.token_budget)
            res.mode = used
            if used == "two_stage":
                ans, usage = two_stage(be, q, max_rooms, max_nodes, deadline=llm_deadline, context=ctx.prompt())
            else:
                ans, usage = be.one_stage(q, max_rooms, max_nodes, deadline=llm_deadline, context=ctx.prompt())
        except LLMFailed as e:
            res.tokens_in, res.tokens_out = e.usage.tokens_in, e.usage.tokens_out
            res.invalid_ids = e.usage.invalid_ids
            return self._fallback(res, q, str(e), max_rooms, max_nodes, ctx)
        choices = apply_context(self.ix, [(r.room_sid, r.node_sids) for r in ans.rooms], ctx, usage.notes)
        res.nodes = response_nodes(self.ix, choices)
        res.reasoning = ans.reasoning
        res.tokens_in, res.tokens_out = usage.tokens_in, usage.tokens_out
        res.invalid_ids = usage.invalid_ids
        res.prompt_tokens_estimated = usage.prompt_tokens_counted
        res.warnings = list(usage.notes)
        res.notes = self._floor_notes(q, ctx) + list(usage.notes)
        res.outcome = SUCCESS if res.nodes else NO_MATCH
        res.message = "; ".join(usage.notes[:5])
        return res

    def _floor_notes(self, q: str, ctx: "_Ctx") -> List[str]:
        """Notes on the robot's level and the query's floor (the LLM reads the floor itself; the notes say what the
        map has)."""
        from .floors import resolve_floor, resolve_robot_level, room_levels
        from .query import parse_query
        levels = room_levels(self.ix)
        rl, n1 = resolve_robot_level(levels, ctx.robot_level)
        pq = parse_query(q)
        _, n2 = resolve_floor(levels, pq.level_text, pq.level_kind, rl or "")
        return [n for n in (n1, n2) if n]

    def _fallback(self, res: RetrievalResult, q: str, why: str, max_rooms: int, max_nodes: int,
                  ctx: "_Ctx") -> RetrievalResult:
        log.warning("retrieval: LLM backend failed (%s)%s", why, "; falling back to offline" if self.cfg.fallback
                    else "")
        if not self.cfg.fallback:
            res.outcome, res.message = BACKEND_ERROR, "LLM backend failed: %s" % why
            return res
        try:
            off = self.offline().retrieve(q, max_rooms, max_nodes, robot_level=ctx.robot_level, exclude=ctx.exclude,
                                          searched=ctx.searched)
        except ModelDirError as e:
            res.outcome = BACKEND_ERROR
            res.message = "LLM backend failed: %s; offline fallback unavailable: %s" % (why, e)
            return res
        off.fallback_used = True
        off.tokens_in, off.tokens_out = res.tokens_in, res.tokens_out
        off.invalid_ids = res.invalid_ids
        off.mode = "offline"
        off.message = "LLM backend failed (%s); answered by the offline retriever" % why
        return off


@dataclass
class _Ctx:
    robot_level: str = ""
    exclude: List[str] = field(default_factory=list)
    searched: List[str] = field(default_factory=list)
    deadline: float = 0.0

    def prompt(self) -> str:
        """Extra lines of the user message (``$context``)."""
        out = []
        if self.robot_level:
            out.append("The robot is on level %s." % self.robot_level)
        if self.searched:
            out.append("Rooms already searched (rank them last): %s." % ", ".join(self.searched[:50]))
        if self.exclude:
            out.append("Nodes already searched (never answer them): %s." % ", ".join(self.exclude[:100]))
        return "\n".join(out)


def _ids(v: Sequence[str]) -> List[str]:
    """The distinct non-blank ids of ``v`` in order, in linear time (a list check made 40,000 exclusions 8 s)."""
    return list(dict.fromkeys(x for x in (str(y).strip() for y in v or ()) if x))


def _bad(res: RetrievalResult, why: str, t0: float) -> RetrievalResult:
    res.outcome, res.message = BAD_QUERY, why
    res.latency_s = time.monotonic() - t0
    return res


def apply_context(ix: MapIndex, choices, ctx: _Ctx, notes: List[str]):
    """An LLM answer under the request's rules: excluded nodes dropped (a room left empty is the room itself),
    searched rooms moved behind the others, rooms on the robot's level first."""
    excl = set(ctx.exclude)
    out = []
    dropped = []  # type: List[str]
    for room, nodes in choices:
        keep = [n for n in nodes if n not in excl]
        dropped.extend(n for n in nodes if n in excl)
        if nodes and not keep and room in excl:
            continue
        out.append((room, keep))
    if dropped:
        notes.append("dropped excluded node ids: %s" % ", ".join(dropped[:10]))
    searched = set(ctx.searched)
    out = [c for c in out if c[0] not in searched] + [c for c in out if c[0] in searched]
    if ctx.robot_level:
        def on(room: str) -> bool:
            a = ix.room_by_sid.get(room)
            return a is not None and ix.room_on(a, ctx.robot_level)
        out = [c for c in out if on(c[0])] + [c for c in out if not on(c[0])]
    return out
