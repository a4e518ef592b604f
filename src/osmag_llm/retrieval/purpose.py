"""Purpose phrasings: "I want to toast some bread" -> look for a toaster, in a kitchen (ROS-free, no model needed).

After a *purpose lead* (``I need to``, ``I want to``, ``I'd like to``, ``where can I``, ``how can I`` ...) the rest
of the query is an activity.  It is matched against the table ``config/retrieval_purposes.json`` (each entry: regular
expressions anchored at the start of the activity, the object to search for, room types that make the activity
plausible).  An activity the table does not know keeps its words without the fillers ("juggle some balls" ->
"juggle balls").  ``find``, ``get``, ``locate`` ... after the lead are not activities ("where can I find a pen" is
a plain object query).
"""
import hashlib
import json
import os
import re
from typing import List, NamedTuple, Optional

TABLE_FILE = "retrieval_purposes.json"

_LEAD = re.compile(r"^(?:(?:please|so|ok|okay|hey|hi)[\s,]+)*(?:i\s+need\s+to|i\s+want\s+to|i\s+wanna|"
                   r"i'?d\s+like\s+to|i\s+would\s+like\s+to|i\s+have\s+to|i\s+must|i\s+should|let\s+me|"
                   r"where\s+(?:can|could|do|should|might)\s+i|how\s+(?:can|could|do)\s+i|can\s+i|is\s+there\s+"
                   r"(?:a\s+place|somewhere)\s+(?:to|where\s+i\s+can))\s+", re.I)
_NOT_ACTIVITY = re.compile(r"^(?:find|get|locate|buy|see|search|look|fetch|grab|borrow|pick\s+up|obtain)\b", re.I)
_DROP = re.compile(r"\b(?:some|my|a|an|the|your|our|his|her|their|this|that|these|those|any)\b", re.I)


class PurposeError(ValueError):
    """The purpose table cannot be used (names the file and the entry)."""


class Purpose(NamedTuple):
    activity: str            # the activity as phrased ("toast some bread")
    object: str              # what to search for ("toaster"; the activity's words when the table has no entry)
    types: List[str]         # room types the activity implies (may be empty)
    known: bool              # True when a table entry matched


class _Entry(NamedTuple):
    patterns: List["re.Pattern"]
    object: str
    types: List[str]


_TABLE = None  # type: Optional[List[_Entry]]
_HASH = ""


def default_table_path() -> str:
    from .prompt import default_prompt_dir
    return os.path.join(os.path.dirname(default_prompt_dir()), TABLE_FILE)


def load_table(path: Optional[str] = None) -> List[_Entry]:
    """Read and check the table (cached for the default path)."""
    global _TABLE, _HASH
    if path is None and _TABLE is not None:
        return _TABLE
    p = path or default_table_path()
    try:
        with open(p, "rb") as f:
            raw = f.read()
        data = json.loads(raw.decode("utf-8"))
    except OSError as e:
        raise PurposeError("cannot read purpose table %s: %s" % (p, e.strerror or e))
    except ValueError as e:
        raise PurposeError("purpose table %s is not valid JSON: %s" % (p, e))
    from . import room_types
    known_types = set(room_types.type_names())
    items = data.get("purposes") if isinstance(data, dict) else None
    if not isinstance(items, list):
        raise PurposeError("purpose table %s: needs a list 'purposes'" % p)
    out = []
    for i, e in enumerate(items):
        where = "%s: purposes[%d]" % (p, i)
        if not isinstance(e, dict) or not isinstance(e.get("match"), list) or not e["match"]:
            raise PurposeError("%s: needs a non-empty list 'match'" % where)
        if not isinstance(e.get("object"), str) or not e["object"].strip():
            raise PurposeError("%s: needs a non-empty string 'object'" % where)
        types = e.get("types", [])
        if not isinstance(types, list) or any(t not in known_types for t in types):
            raise PurposeError("%s: 'types' must list room types of room_types.py, got %r" % (where, types))
        pats = []
        for m in e["match"]:
            try:
                pats.append(re.compile(str(m), re.I))
            except re.error as x:
                raise PurposeError("%s: bad regular expression %r: %s" % (where, m, x))
        out.append(_Entry(pats, e["object"].strip(), list(types)))
    if path is None:
        _TABLE = out
        _HASH = hashlib.sha256(raw).hexdigest()[:12]
    return out


def table_hash() -> str:
    load_table()
    return _HASH


def split_lead(text: str) -> Optional[str]:
    """The activity after a purpose lead, or None when the text has no lead / the lead asks to find something."""
    mo = _LEAD.match(text.strip())
    if not mo:
        return None
    rest = text.strip()[mo.end():].strip()
    if not rest or _NOT_ACTIVITY.match(rest):
        return None
    return rest


def parse_purpose(text: str) -> Optional[Purpose]:
    """A :class:`Purpose` when ``text`` starts with a purpose lead followed by an activity, else None."""
    act = split_lead(text)
    if act is None:
        return None
    act = re.sub(r"[\s?.!,;:]+$", "", act)
    for e in load_table():
        for rx in e.patterns:
            if rx.match(act):
                return Purpose(act, e.object, list(e.types), True)
    words = " ".join(_DROP.sub(" ", act).split())
    words = re.sub(r"^to\s+", "", words)
    return Purpose(act, words or act, [], False)
