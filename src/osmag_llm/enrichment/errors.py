"""The one error type of the enrichment inputs: names the file, the entry and the field."""
from typing import Optional


class EnrichInputError(ValueError):
    """A bad input file (instances, keyframes, transform, point cloud).  ``str()`` is one line:
    ``<file>: <entry>: field '<field>': <what>`` (entry and field when known)."""

    def __init__(self, path: str, what: str, entry: Optional[str] = None, field: Optional[str] = None):
        self.path = path
        self.entry = entry
        self.field = field
        self.what = what
        parts = [path]
        if entry:
            parts.append(entry)
        if field:
            parts.append("field '%s'" % field)
        parts.append(what)
        super().__init__(": ".join(parts))
