"""LLM backend over any OpenAI-compatible chat server (:class:`~osmag_llm.llm.OpenAIChat`).

One question = one chat completion, validated by :func:`~osmag_llm.retrieval.schema.validate_answer`; when nothing
valid remains the question is asked once more with the assistant's answer and the error appended
(``config/prompts/retrieval_retry.txt``).  Transport failures (timeouts, 5xx after the client's own retries, 4xx,
garbage bodies) and a second unusable answer raise :class:`LLMFailed`; the retriever then falls back to the offline
retriever.
"""
import logging
import re
import time
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Tuple

from ...llm.openai_chat import ChatError, OpenAIChat
from .. import tokens
from ..mapindex import MapIndex
from ..prompt import PromptSet, messages_text, one_stage_messages, retry_message, simplified_map
from ..schema import EXAMPLE_IDS, AnswerError, ParsedAnswer, count_invalid_ids, response_schema, validate_answer

log = logging.getLogger("osmag_llm.retrieval")


class LLMFailed(Exception):
    """The LLM gave no usable answer (after the retry); carries the tokens spent."""

    def __init__(self, message: str, usage: "Usage"):
        super().__init__(message)
        self.usage = usage


@dataclass
class Usage:
    tokens_in: int = 0
    tokens_out: int = 0
    calls: int = 0
    prompt_tokens_counted: int = 0          # our own count of what we sent (tiktoken / estimate)
    invalid_ids: int = 0                    # ids in the raw answers not usable as given (before validation)
    notes: List[str] = field(default_factory=list)

    def add(self, other: "Usage") -> None:
        self.tokens_in += other.tokens_in
        self.tokens_out += other.tokens_out
        self.calls += other.calls
        self.prompt_tokens_counted += other.prompt_tokens_counted
        self.invalid_ids += other.invalid_ids
        self.notes.extend(other.notes)


class OpenAIBackend:
    def __init__(self, ix: MapIndex, chat: OpenAIChat, prompts: PromptSet, max_output_tokens: int = 600,
                 constrain_ids: bool = True):
        self.ix = ix
        self.chat = chat
        self.prompts = prompts
        self.max_output_tokens = max_output_tokens
        self.constrain_ids = constrain_ids
        self.suspicious = instruction_like_texts(ix)   # id -> map text that reads like an instruction
        self._map_text = None  # type: Optional[str]
        self._rooms_text = None  # type: Optional[str]

    @property
    def backend_id(self) -> str:
        return "openai:%s@%s" % (self.chat.cfg.model, self.chat.cfg.base_url)

    @property
    def name(self) -> str:
        return "openai:%s" % self.chat.cfg.model

    def map_text(self) -> str:
        if self._map_text is None:
            self._map_text = simplified_map(self.ix.map, with_nodes=True, index=self.ix)
        return self._map_text

    def rooms_text(self) -> str:
        if self._rooms_text is None:
            self._rooms_text = simplified_map(self.ix.map, with_nodes=False, index=self.ix)
        return self._rooms_text

    def one_stage_prompt_tokens(self, query: str, max_rooms: int, max_nodes: int) -> int:
        return tokens.count_upper(messages_text(one_stage_messages(self.prompts, self.map_text(), query, max_rooms,
                                                                   max_nodes)))

    # ---- one question with validation and one retry -----------------------------------------------------------
    def id_enums(self, rooms: Optional[List[str]] = None) -> Optional[Dict[str, List[str]]]:
        """room id -> its node ids (all rooms, or ``rooms``), for the constrained schema; None when off."""
        if not self.constrain_ids:
            return None
        keep = self.ix.rooms if rooms is None else [self.ix.room_by_sid[r] for r in rooms if r in self.ix.room_by_sid]
        return {a.sid: [s.sid for s in self.ix.nodes_in(a)] for a in keep}

    def ask(self, messages: List[Dict[str, str]], schema: Dict, validate: Callable[[str], ParsedAnswer],
            max_rooms: int, max_nodes: int, stage: str = "", deadline: Optional[float] = None,
            allowed_rooms: Optional[List[str]] = None) -> Tuple[ParsedAnswer, Usage]:
        usage = Usage()
        msgs = list(messages)
        last_err = ""
        for attempt in (1, 2):
            counted = tokens.count(messages_text(msgs))
            usage.prompt_tokens_counted += counted
            try:
                reply = self.chat.complete(msgs, json_schema=schema, max_tokens=self.max_output_tokens,
                                           deadline=deadline, strict=True)
            except ChatError as e:
                raise LLMFailed("%s%s" % (stage and stage + ": ", e), usage)
            usage.calls += 1
            usage.tokens_in += reply.tokens_in or counted
            usage.tokens_out += reply.tokens_out or tokens.count(reply.text)
            n_bad, bad = count_invalid_ids(reply.text, self.ix, allowed_rooms)
            if n_bad:
                usage.invalid_ids += n_bad
                copied = [b for b in bad if b in EXAMPLE_IDS]
                if copied:
                    usage.notes.append("the answer copied the prompt's example id(s) %s" % ", ".join(copied[:3]))
            try:
                parsed = validate(reply.text)
            except AnswerError as e:
                last_err = str(e)
                log.warning("retrieval%s: unusable LLM answer (attempt %d): %s", stage and " " + stage, attempt, e)
                if attempt == 1:
                    msgs = msgs + [{"role": "assistant", "content": reply.text[:4000]},
                                   retry_message(self.prompts, last_err, max_rooms, max_nodes)]
                    continue
                raise LLMFailed("%sno usable answer after a retry: %s" % (stage and stage + ": ", last_err), usage)
            if attempt == 2:
                parsed.notes.insert(0, "first answer unusable (%s); the retry was usable" % last_err)
            usage.notes.extend(parsed.notes)
            usage.notes.extend(self.injection_notes(parsed))
            return parsed, usage
        raise LLMFailed("unreachable", usage)  # pragma: no cover

    def injection_notes(self, parsed: ParsedAnswer) -> List[str]:
        """A note per answered room / node whose map text reads like an instruction (the answer may follow it)."""
        out = []
        for r in parsed.rooms:
            for i in [r.room_sid] + list(r.node_sids):
                if i in self.suspicious:
                    out.append("answer names %s, whose map text reads like an instruction ('%s'): the LLM may have "
                               "followed map text" % (i, self.suspicious[i][:60]))
        return out

    def one_stage(self, query: str, max_rooms: int, max_nodes: int, deadline: Optional[float] = None,
                  context: str = ""):
        msgs = one_stage_messages(self.prompts, self.map_text(), query, max_rooms, max_nodes, context)
        return self.ask(msgs, response_schema(max_rooms, max_nodes, rooms=self.id_enums()),
                        lambda t: validate_answer(t, self.ix, max_rooms, max_nodes), max_rooms, max_nodes,
                        deadline=deadline)


_INSTRUCTION = re.compile(r"\b(?:ignore|disregard|forget)\b.{0,40}\b(?:instructions?|rules?|prompt|above|previous)\b|"
                          r"\b(?:you must|you should|always) (?:answer|choose|return|reply|say|output)\b|"
                          r"\b(?:answer|respond|reply) (?:only )?with\b|\bsystem prompt\b|\bassistant:|"
                          r"\bnew instructions?\b", re.I)


def instruction_like_texts(ix: MapIndex) -> Dict[str, str]:
    """Ids of rooms and nodes whose name, description or list reads like an instruction to the LLM."""
    out = {}  # type: Dict[str, str]
    for a in ix.rooms:
        for t in (a.name, a.description):
            if t and _INSTRUCTION.search(t):
                out[a.sid] = " ".join(t.split())
    for sid, s in ix.node_by_sid.items():
        t = " ".join([s.label] + list(s.observed or []))
        if _INSTRUCTION.search(t):
            out[sid] = " ".join(t.split())
    return out


def timed(fn, *a, **kw):
    t0 = time.monotonic()
    out = fn(*a, **kw)
    return out, time.monotonic() - t0
