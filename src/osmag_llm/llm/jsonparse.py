"""Pull a JSON value out of an LLM answer: plain JSON, JSON inside markdown fences, or JSON embedded in prose."""
import json
import re
from typing import Any

_FENCE = re.compile(r"```[ \t]*([A-Za-z0-9_+-]*)[ \t]*\r?\n?(.*?)```", re.S)


class NotJSON(ValueError):
    """The text holds no parseable JSON value."""


def extract_json(text: str) -> Any:
    """The first JSON object/array found in ``text``; raises :class:`NotJSON` with a short reason otherwise."""
    if text is None:
        raise NotJSON("empty answer")
    s = text.strip()
    if not s:
        raise NotJSON("empty answer")
    # strip reasoning blocks some local models emit (<think>...</think>)
    s = re.sub(r"<think>.*?</think>", "", s, flags=re.S).strip()
    try:
        return json.loads(s)
    except ValueError:
        pass
    for m in _FENCE.finditer(s):
        body = m.group(2).strip()
        try:
            return json.loads(body)
        except ValueError:
            continue
    dec = json.JSONDecoder()
    for i, ch in enumerate(s):
        if ch in "{[":
            try:
                val, _ = dec.raw_decode(s[i:])
                return val
            except ValueError:
                continue
    snippet = " ".join(s.split())[:80]
    raise NotJSON("no JSON object in the answer (starts: %r)" % snippet)
