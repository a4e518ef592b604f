"""Pull a JSON value out of an LLM answer: plain JSON, JSON inside markdown fences, or JSON embedded in prose.

Bounded work on hostile answers: answers over :data:`MAX_ANSWER_CHARS` are refused; candidate starts are decoded in
place (no copy of the rest of the text per candidate), a ``{`` directly followed by another ``{`` is skipped (no
JSON object starts so), at most :data:`MAX_CANDIDATES` starts are tried, and nesting deeper than the decoder's
recursion limit counts as no JSON.  A 10 MB run of ``{`` is refused in microseconds; 1 MB of it ends in
milliseconds (was 33 s: every candidate copied and re-scanned the rest).
"""
import json
import re
from typing import Any

_FENCE = re.compile(r"```[ \t]*([A-Za-z0-9_+-]*)[ \t]*\r?\n?(.*?)```", re.S)
_THINK = re.compile(r"<think>.*?</think>", re.S)
_OPEN = re.compile(r"[\[{]")
_WS = " \t\r\n"
MAX_ANSWER_CHARS = 1000000
MAX_CANDIDATES = 256
MAX_FENCES = 16


class NotJSON(ValueError):
    """The text holds no parseable JSON value."""


def _loads(s: str):
    try:
        return True, json.loads(s)
    except (ValueError, RecursionError):
        return False, None


def _strip_think(s: str) -> str:
    if "<think>" not in s:
        return s
    if "</think>" not in s:             # unclosed: the regex would rescan the rest from every <think>
        return s
    return _THINK.sub("", s)


def extract_json(text: str) -> Any:
    """The first JSON object/array found in ``text``; raises :class:`NotJSON` with a short reason otherwise."""
    if text is None:
        raise NotJSON("empty answer")
    if len(text) > MAX_ANSWER_CHARS:
        raise NotJSON("answer is %d characters, over the %d this parser reads" % (len(text), MAX_ANSWER_CHARS))
    s = text.strip()
    if not s:
        raise NotJSON("empty answer")
    # strip reasoning blocks some local models emit (<think>...</think>)
    s = _strip_think(s).strip()
    ok, val = _loads(s)
    if ok:
        return val
    if "```" in s:
        for k, m in enumerate(_FENCE.finditer(s)):
            if k >= MAX_FENCES:
                break
            ok, val = _loads(m.group(2).strip())
            if ok:
                return val
    dec = json.JSONDecoder()
    tried = 0
    n = len(s)
    for m in _OPEN.finditer(s):
        i = m.start()
        if s[i] == "{":
            j = i + 1
            while j < n and s[j] in _WS:
                j += 1
            if j < n and s[j] == "{":
                continue
        tried += 1
        if tried > MAX_CANDIDATES:
            break
        try:
            val, _ = dec.raw_decode(s, i)
            return val
        except (ValueError, RecursionError):
            continue
    snippet = " ".join(s[:400].split())[:80]
    raise NotJSON("no JSON object in the answer (starts: %r)" % snippet)
