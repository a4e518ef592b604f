"""Text from outside (queries, labels, server answers) made safe for one log line.

``log_text(s)``: control characters and line breaks escaped (``\\n``, ``\\x1b``; a query cannot forge a second log
line or colour a terminal), non-text values shown by type, and anything over ``limit`` characters cut with a note of
how much was left out (a refused 1 MB query costs one short line).
"""
from typing import Any

DEFAULT_LIMIT = 200


def log_text(s: Any, limit: int = DEFAULT_LIMIT) -> str:
    if s is None:
        return "<none>"
    if not isinstance(s, str):
        if isinstance(s, bytes):
            s = s.decode("utf-8", "replace")
        else:
            return "<%s>" % type(s).__name__
    cut = len(s) > limit
    head = s[:limit]
    out = []
    for ch in head:
        o = ord(ch)
        if ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\r":
            out.append("\\r")
        elif ch == "\t":
            out.append("\\t")
        elif o < 0x20 or o == 0x7f or 0x80 <= o < 0xa0 or o in (0x2028, 0x2029):
            out.append("\\x%02x" % o if o < 0x100 else "\\u%04x" % o)
        else:
            out.append(ch)
    text = "".join(out)
    if cut:
        text += "...(+%d chars)" % (len(s) - limit)
    return text
