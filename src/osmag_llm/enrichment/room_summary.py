"""Room descriptions (``semantic_osmAG:description``): an LLM summary of a room's contents, or an offline one.

:class:`LlmSummarizer` fills ``config/prompts/enrich_room_description.txt`` ($name, $usage, $level, $objects,
$observed) and keeps the first two sentences of the answer; when the call fails or the answer is empty it falls back
to :class:`OfflineSummarizer` (and says so in ``last_warning``), so a run never stops on the LLM.
"""
import logging
import re
from dataclasses import dataclass, field
from typing import List, Optional

from .prompts import fill

log = logging.getLogger("osmag_llm.enrichment")

MAX_CHARS = 400


@dataclass
class RoomContents:
    name: str
    usage: str = ""
    level: str = ""
    objects: List[str] = field(default_factory=list)     # object node names (may repeat: counted)
    observed: List[str] = field(default_factory=list)    # viewpoint observed items (may repeat)


def _unique(items: List[str]) -> List[str]:
    out = []  # type: List[str]
    for it in items:
        it = " ".join(it.split()).strip().lower()
        if it and it not in out:
            out.append(it)
    return out


def _join(items: List[str]) -> str:
    if not items:
        return ""
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + " and " + items[-1]


def _article(word: str) -> str:
    return "an" if word[:1].lower() in "aeiou" else "a"


class Summarizer(object):
    """``describe(RoomContents) -> str`` (one or two sentences)."""

    name = "summary"
    last_warning = ""       # set when the description is a fallback

    def describe(self, room: RoomContents) -> str:
        raise NotImplementedError


class OfflineSummarizer(Summarizer):
    """Composes a description from the room's usage, objects and views; no model."""

    name = "offline"

    def __init__(self, max_items: int = 12):
        self.max_items = max_items

    def describe(self, room: RoomContents) -> str:
        self.last_warning = ""
        kind = (room.usage or "").replace("_", " ").strip()
        title = room.name or "This room"
        objs = _unique(room.objects)[:self.max_items]
        seen = [o for o in _unique(room.observed) if o not in objs][:max(0, self.max_items - len(objs))]
        first = "%s: %s" % (title, ("%s %s" % (_article(kind), kind)) if kind else "a room")
        first += (" with %s." % _join(objs)) if objs else "."
        text = first[0].upper() + first[1:]
        if seen:
            text += " Also seen here: %s." % _join(seen)
        return text


class LlmSummarizer(Summarizer):
    """One chat completion per room (any object with ``complete(messages, max_tokens=...) -> reply.text``)."""

    def __init__(self, chat, template: str, fallback: Optional[Summarizer] = None, max_tokens: int = 120):
        self.chat = chat
        self.template = template
        self.fallback = fallback or OfflineSummarizer()
        self.max_tokens = max_tokens
        self.name = "llm:%s" % (getattr(getattr(chat, "cfg", None), "model", "") or "llm")

    def prompt(self, room: RoomContents) -> str:
        return fill(self.template, {"name": room.name or "(unnamed)", "usage": room.usage or "unknown",
                                    "level": room.level or "unknown",
                                    "objects": ", ".join(_unique(room.objects)) or "none",
                                    "observed": ", ".join(_unique(room.observed)) or "none"})

    def describe(self, room: RoomContents) -> str:
        self.last_warning = ""
        from ..llm import ChatError
        try:
            text = self.chat.complete([{"role": "user", "content": self.prompt(room)}],
                                      max_tokens=self.max_tokens).text
        except ChatError as e:
            self.last_warning = "LLM description failed (%s); used the offline description" % e
            return self.fallback.describe(room)
        clean = clean_description(text)
        if not clean:
            self.last_warning = "LLM description unusable (%r); used the offline description" % (text or "")[:80]
            return self.fallback.describe(room)
        return clean


def clean_description(text: str) -> str:
    """First two sentences, one line, quotes and "Description:" lead-ins removed, at most MAX_CHARS."""
    t = (text or "").strip()
    t = re.sub(r"^```[a-zA-Z]*\s*|```\s*$", "", t).strip()
    t = re.sub(r"^(?:room\s+)?description\s*:\s*", "", t, flags=re.I)
    t = " ".join(t.split()).strip("\"'` ")
    if not re.search(r"[A-Za-z]", t):
        return ""
    sents = re.findall(r"[^.!?]+[.!?]+|[^.!?]+$", t)
    t = " ".join(s.strip() for s in sents[:2]).strip()
    if len(t) > MAX_CHARS:
        t = t[:MAX_CHARS].rsplit(" ", 1)[0].rstrip(",;:") + "."
    return t
