"""Response cache: (query, map content hash, backend, prompt version, mode, limits) -> answer.

Repeated queries cost nothing: a hit returns the stored answer with ``cached=True`` and zero tokens.  Kept in memory
(LRU) and, when a directory is given, as one JSON file per key (shared by the CLI and the ROS node).  Only
successful answers that did not need a fallback are stored.
"""
import hashlib
import json
import logging
import os
import tempfile
import threading
from collections import OrderedDict
from typing import Optional

from .result import SUCCESS, RetrievalResult

log = logging.getLogger("osmag_llm.retrieval")

CACHE_FORMAT = "1"


def cache_key(query: str, map_hash: str, backend_id: str, prompt_version: str, mode: str, max_rooms: int,
              max_nodes: int) -> str:
    q = " ".join(query.lower().split())
    blob = json.dumps([CACHE_FORMAT, q, map_hash, backend_id, prompt_version, mode, int(max_rooms), int(max_nodes)])
    return hashlib.sha256(blob.encode("utf-8")).hexdigest()[:32]


class ResponseCache:
    def __init__(self, directory: Optional[str] = None, max_entries: int = 512):
        self.dir = os.path.join(directory, "responses") if directory else None
        self.max_entries = max_entries
        self._mem = OrderedDict()  # type: OrderedDict
        self._lock = threading.Lock()
        self.hits = 0
        self.misses = 0

    def get(self, key: str) -> Optional[RetrievalResult]:
        with self._lock:
            d = self._mem.get(key)
            if d is not None:
                self._mem.move_to_end(key)
        if d is None and self.dir:
            path = os.path.join(self.dir, key + ".json")
            try:
                with open(path, encoding="utf-8") as f:
                    d = json.load(f)
            except (OSError, ValueError):
                d = None
            if d is not None:
                self._remember(key, d)
        if d is None:
            self.misses += 1
            return None
        try:
            r = RetrievalResult.from_dict(d)
        except (TypeError, ValueError, KeyError):
            self.misses += 1
            return None
        self.hits += 1
        return r

    def put(self, key: str, result: RetrievalResult) -> None:
        if result.outcome != SUCCESS or result.fallback_used:
            return
        d = result.to_dict()
        self._remember(key, d)
        if self.dir:
            try:
                os.makedirs(self.dir, exist_ok=True)
                fd, tmp = tempfile.mkstemp(dir=self.dir, suffix=".json.tmp")
                with os.fdopen(fd, "w", encoding="utf-8") as f:
                    json.dump(d, f)
                os.replace(tmp, os.path.join(self.dir, key + ".json"))
            except OSError as e:
                log.warning("response cache: cannot write %s: %s", self.dir, e)

    def _remember(self, key: str, d: dict) -> None:
        with self._lock:
            self._mem[key] = d
            self._mem.move_to_end(key)
            while len(self._mem) > self.max_entries:
                self._mem.popitem(last=False)

    def clear(self) -> None:
        with self._lock:
            self._mem.clear()
