"""Response cache: (query, map content hash, backend, prompt version, mode, limits) -> answer.

Repeated queries cost nothing: a hit returns the stored answer with ``cached=True`` and zero tokens.  Kept in memory
(LRU) and, when a directory is given, as one JSON file per key (shared by the CLI and the ROS node).  Only
successful answers that did not need a fallback are stored.

Nothing read back is trusted: an entry that is not a well-formed answer (bad JSON, wrong types, over
:data:`MAX_ENTRY_BYTES`) is a miss and is deleted; a hit is validated against the map like a fresh LLM answer (every
room must be a room of the map, every node a semantic node of that room; the rest is dropped and counted) and its
nodes are rebuilt from the map (positions, names, labels), so a planted entry cannot send the robot anywhere the map
does not hold.  The directory is bounded: entries older than ``max_age_s`` are misses and are removed, and after
writes the oldest files go until at most ``max_files`` files and ``max_bytes`` bytes remain.
"""
import hashlib
import json
import logging
import os
import tempfile
import threading
import time
from collections import OrderedDict
from typing import Any, List, Optional

from .result import KIND_ROOM, SUCCESS, RetrievalResult

log = logging.getLogger("osmag_llm.retrieval")

CACHE_FORMAT = "1"
MAX_ENTRY_BYTES = 256 * 1024
DEFAULT_MAX_FILES = 2000
DEFAULT_MAX_BYTES = 64 * 1024 * 1024
DEFAULT_MAX_AGE_S = 30 * 24 * 3600.0
PRUNE_EVERY = 32          # puts between two scans of the directory


def cache_key(query: str, map_hash: str, backend_id: str, prompt_version: str, mode: str, max_rooms: int,
              max_nodes: int) -> str:
    q = " ".join(query.lower().split())
    blob = json.dumps([CACHE_FORMAT, q, map_hash, backend_id, prompt_version, mode, int(max_rooms), int(max_nodes)])
    return hashlib.sha256(blob.encode("utf-8")).hexdigest()[:32]


def validate_against_map(r: RetrievalResult, ix: Any) -> Optional[RetrievalResult]:
    """The answer with only rooms / nodes that exist in the map index ``ix`` (a :class:`~.mapindex.MapIndex`),
    rebuilt from the map; None when nothing valid remains."""
    from .mapindex import response_nodes
    choices = []  # type: List[tuple]
    dropped = 0
    for n in r.nodes:
        room = ix.room_by_sid.get(n.room_id) if isinstance(n.room_id, str) else None
        if room is None:
            dropped += 1
            continue
        if not choices or choices[-1][0] != room.sid:
            choices.append((room.sid, []))
        if n.kind == KIND_ROOM and n.node_id == room.sid:
            continue
        s = ix.node_by_sid.get(n.node_id) if isinstance(n.node_id, str) else None
        if s is None or s.room != room.id:
            dropped += 1
            continue
        if s.sid not in choices[-1][1]:
            choices[-1][1].append(s.sid)
    merged = OrderedDict()  # type: OrderedDict
    for sid, nodes in choices:   # a room named twice keeps its first place
        merged.setdefault(sid, [])
        merged[sid].extend(x for x in nodes if x not in merged[sid])
    if not merged:
        return None
    r.nodes = response_nodes(ix, list(merged.items()))
    if dropped:
        r.warnings = list(r.warnings) + ["cached answer: %d node(s) not in the map dropped" % dropped]
    return r


class ResponseCache:
    def __init__(self, directory: Optional[str] = None, max_entries: int = 512, max_files: int = DEFAULT_MAX_FILES,
                 max_bytes: int = DEFAULT_MAX_BYTES, max_age_s: float = DEFAULT_MAX_AGE_S):
        self.dir = os.path.join(directory, "responses") if directory else None
        self.max_entries = max_entries
        self.max_files, self.max_bytes, self.max_age_s = int(max_files), int(max_bytes), float(max_age_s)
        self._mem = OrderedDict()  # type: OrderedDict
        self._lock = threading.Lock()
        self._puts = 0
        self.hits = 0
        self.misses = 0
        self.rejected = 0          # entries read back that were malformed, too old or not in the map

    def _path(self, key: str) -> Optional[str]:
        if not self.dir or not key or any(c not in "0123456789abcdef" for c in key):
            return None
        return os.path.join(self.dir, key + ".json")

    def _read(self, key: str) -> Optional[dict]:
        path = self._path(key)
        if path is None:
            return None
        try:
            st = os.stat(path)
        except OSError:
            return None
        bad = st.st_size > MAX_ENTRY_BYTES or time.time() - st.st_mtime > self.max_age_s
        d = None
        if not bad:
            try:
                with open(path, encoding="utf-8") as f:
                    d = json.load(f)
            except (OSError, ValueError, RecursionError):
                bad = True
        if bad or not isinstance(d, dict):
            self._drop_file(path)
            return None
        return d

    def _drop_file(self, path: str) -> None:
        self.rejected += 1
        try:
            os.unlink(path)
        except OSError:
            pass

    def get(self, key: str, index: Any = None) -> Optional[RetrievalResult]:
        """The cached answer, or None.  ``index`` (the map's MapIndex): validate and rebuild it against the map."""
        with self._lock:
            d = self._mem.get(key)
            if d is not None:
                self._mem.move_to_end(key)
        if d is None:
            d = self._read(key)
            if d is not None:
                self._remember(key, d)
        r = None
        if d is not None:
            try:
                r = RetrievalResult.from_dict(d)
                if not isinstance(r.nodes, list) or not all(isinstance(x, str) for x in (r.reasoning, r.message)):
                    raise TypeError("malformed")
                if index is not None:
                    r = validate_against_map(r, index)
            except Exception as e:  # noqa: BLE001 (anything in a cache file: a miss, never a crash)
                log.warning("response cache: entry %s is not a usable answer (%s): ignored", key[:12],
                            type(e).__name__)
                r = None
            if r is None:
                self._forget(key)
                path = self._path(key)
                if path and os.path.exists(path):
                    self._drop_file(path)
                else:
                    self.rejected += 1
        if r is None:
            self.misses += 1
            return None
        self.hits += 1
        return r

    def put(self, key: str, result: RetrievalResult) -> None:
        if result.outcome != SUCCESS or result.fallback_used:
            return
        d = result.to_dict()
        self._remember(key, d)
        path = self._path(key)
        if path is None:
            return
        try:
            os.makedirs(self.dir, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.dir, suffix=".json.tmp")
            try:
                with os.fdopen(fd, "w", encoding="utf-8") as f:
                    json.dump(d, f)
                os.replace(tmp, path)
            except BaseException:
                if os.path.exists(tmp):
                    os.unlink(tmp)
                raise
        except OSError as e:
            log.warning("response cache: cannot write %s: %s", self.dir, e)
            return
        self._puts += 1
        if self._puts % PRUNE_EVERY == 1:
            self.prune()

    def prune(self) -> int:
        """Remove entries over age, then the oldest until the file and byte limits hold.  Returns files removed."""
        if not self.dir:
            return 0
        try:
            names = os.listdir(self.dir)
        except OSError:
            return 0
        now = time.time()
        files = []
        removed = 0
        for n in names:
            p = os.path.join(self.dir, n)
            try:
                st = os.stat(p)
            except OSError:
                continue
            stale_tmp = n.endswith(".json.tmp") and now - st.st_mtime > 3600
            if stale_tmp or (n.endswith(".json") and now - st.st_mtime > self.max_age_s):
                try:
                    os.unlink(p)
                    removed += 1
                except OSError:
                    pass
            elif n.endswith(".json"):
                files.append((st.st_mtime, st.st_size, p))
        files.sort()
        total = sum(f[1] for f in files)
        while files and (len(files) > self.max_files or total > self.max_bytes):
            _, size, p = files.pop(0)
            try:
                os.unlink(p)
                removed += 1
            except OSError:
                pass
            total -= size
        return removed

    def _remember(self, key: str, d: dict) -> None:
        with self._lock:
            self._mem[key] = d
            self._mem.move_to_end(key)
            while len(self._mem) > self.max_entries:
                self._mem.popitem(last=False)

    def _forget(self, key: str) -> None:
        with self._lock:
            self._mem.pop(key, None)

    def clear(self) -> None:
        with self._lock:
            self._mem.clear()
