"""Errors and warnings of the osmAG map model.

Every hard error is a :class:`MapError` carrying the file, the line and the offending element, so a CLI can print one
clear line and a test can assert on the culprit.  Untidy but usable maps load with :class:`MapWarning` entries.
"""
from dataclasses import dataclass
from typing import Optional


class MapError(Exception):
    """A map that cannot be loaded (or an invalid edit).  ``str(err)`` is one line: ``file:line: element: message``."""

    def __init__(self, message: str, path: str = "", line: Optional[int] = None, element: str = ""):
        self.message = message
        self.path = path
        self.line = line
        self.element = element
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = self.path or "<map>"
        if self.line:
            where += ":%d" % self.line
        if self.element:
            where += ": " + self.element
        # a value quoted from the file may hold a line break (``ref='1&#10;x'``): written as \n, \r, one line
        return ("%s: %s" % (where, self.message)).replace("\n", "\\n").replace("\r", "\\r")


@dataclass
class MapWarning:
    """Something untidy that the loader repaired or inferred.  ``code`` is a stable machine-readable name."""

    code: str
    message: str
    element: str = ""       # e.g. "way -151980 '1d-204'"
    line: Optional[int] = None

    def __str__(self) -> str:
        where = "line %d: " % self.line if self.line else ""
        elem = self.element + ": " if self.element else ""
        return "%s%s%s [%s]" % (where, elem, self.message, self.code)


# Warning codes (documented in docs/osmag_map_model.md).
UNCLOSED_RING = "unclosed_ring"
PASSAGE_EXTRA_NODES = "passage_extra_nodes"
REF_INFERRED = "ref_inferred"
REF_UNRESOLVED = "ref_unresolved"
UNREFERENCED_NODE = "unreferenced_node"
DUPLICATE_NAME = "duplicate_name"
NO_ROOT = "no_root"
SEMANTIC_NO_ROOM = "semantic_no_room"
SEMANTIC_OUTSIDE_ROOM = "semantic_outside_room"
DUPLICATE_STABLE_ID = "duplicate_stable_id"
BAD_VALUE = "bad_value"
ZERO_AREA = "zero_area"
SELF_INTERSECTING = "self_intersecting"
ROOM_DISCONNECTED = "room_disconnected"
