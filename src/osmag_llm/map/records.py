"""The loader's input: an OSM file's top-level ``<node>`` and ``<way>`` elements as plain records.

Two sources give the same records:

- :func:`records_from_tree` walks a parsed lxml tree (maps merged with observations, callers holding a tree);
- :func:`stream_records` reads the bytes through libxml2's SAX interface (an lxml parser target: no tree, no
  element objects) and takes each element's line from a scan of the bytes for the start tags: a 50,000-room map
  (49 MB) costs ~0.5 GB in all instead of the ~0.93 GB of its tree alone, and is read faster.  It answers ``None``
  for input it cannot read exactly (a comment, CDATA, DOCTYPE or processing instruction after the declaration, a
  namespace, a lone CR, a non-ASCII-compatible encoding) and for input the whole-tree reader must judge (a syntax
  error, a root that is not ``<osm>``), so every error message stays the one :func:`.xml_io.parse_osm_bytes`
  gives.

Lines are those of the ``>`` that ends each element's start tag, libxml2's ``sourceline``.  Past line 65,535 libxml2
keeps no line in its tree (16 bits) and reports the line where the element's next text ends; the streaming reader
counts the file's own lines there, as the C++ model does.

Records hold raw attribute strings; the loader validates them in its own order (all nodes, then all ways), so the
first error reported does not depend on the source.
"""
import re
from typing import Callable, List, NamedTuple, Optional

from lxml import etree

from .xml_io import parse_osm_bytes, parser_options


class NodeRec(NamedTuple):
    id: Optional[str]
    lat: Optional[str]
    lon: Optional[str]
    tags: dict
    line: Optional[int]
    xy: bool              # x and y attributes present (read only when lat or lon is missing)


class WayRec(NamedTuple):
    id: Optional[str]
    tags: dict
    refs: list            # the ``ref`` of each ``<nd>`` child (None when it has none), in order
    line: Optional[int]


class Records:
    """``nodes`` / ``ways`` in file order, the root's line and ``nd_line(way_index, k)``: the line of the k-th
    ``<nd>`` of the way (for an error message; may re-read the file)."""

    def __init__(self, nodes: List[NodeRec], ways: List[WayRec], root_line: Optional[int],
                 nd_line: Callable[[int, int], Optional[int]]):
        self.nodes = nodes
        self.ways = ways
        self.root_line = root_line
        self.nd_line = nd_line


def _node_rec(el) -> NodeRec:
    a = el.attrib
    tags = {}
    if len(el):          # most nodes have no children: skip the search
        for t in el.iterchildren("tag"):
            k = t.get("k")
            if k is not None:
                tags[k] = t.get("v", "")
    lat, lon = a.get("lat"), a.get("lon")
    xy = (lat is None or lon is None) and a.get("x") is not None and a.get("y") is not None
    return NodeRec(a.get("id"), lat, lon, tags, el.sourceline, xy)


def _way_rec(el) -> WayRec:
    tags = {}
    refs = []
    for c in el:         # one pass: <nd> and <tag> children (comments and others have a non-string tag)
        t = c.tag
        if t == "nd":
            refs.append(c.get("ref"))
        elif t == "tag":
            k = c.get("k")
            if k is not None:
                tags[k] = c.get("v", "")
    return WayRec(el.get("id"), tags, refs, el.sourceline)


def records_from_tree(tree) -> Records:
    root = tree.getroot()
    way_els = root.findall("way")

    def nd_line(w: int, k: int) -> Optional[int]:
        return way_els[w].findall("nd")[k].sourceline

    return Records([_node_rec(el) for el in root.iterchildren("node")], [_way_rec(el) for el in way_els],
                   root.sourceline, nd_line)


# The start tag of a <node> or <way>, to its closing ">" (attribute values may hold ">"; never "<").
_START_TAG = re.compile(rb"<(?:node|way)(?=[\s/>])[^>\"']*(?:(?:\"[^\"]*\"|'[^']*')[^>\"']*)*>")
_DECL = re.compile(rb"^(?:\xef\xbb\xbf)?<\?xml[^>]*?\?>")
_DECL_ENCODING = re.compile(rb"encoding\s*=\s*[\"']([^\"']*)[\"']")
_ASCII_SAFE = (b"utf-8", b"utf8", b"us-ascii", b"ascii")


class _Target:
    """lxml parser target: the records of the root's <node> / <way> children, and for each of them the ordinal of
    its start tag among all <node> / <way> start tags (any depth): its line comes from :data:`_START_TAG`."""

    def __init__(self):
        self.depth = 0
        self.seen = 0            # <node> / <way> start tags so far
        self.nodes = []  # type: List[list]
        self.ways = []  # type: List[list]
        self.tags = None  # type: Optional[dict]
        self.refs = None  # type: Optional[list]
        self.root_tag = None

    def start(self, tag, a):
        d = self.depth = self.depth + 1
        if tag == "node" or tag == "way":
            self.seen += 1
        if d == 2:
            if tag == "node":
                self.tags = {}
                self.refs = None
                self.nodes.append([a.get("id"), a.get("lat"), a.get("lon"), self.tags, self.seen - 1,
                                   "x" in a and "y" in a])
            elif tag == "way":
                self.tags = {}
                self.refs = []
                self.ways.append([a.get("id"), self.tags, self.refs, self.seen - 1])
            else:
                self.tags = None
        elif d == 3 and self.tags is not None:
            if tag == "tag":
                k = a.get("k")
                if k is not None:
                    self.tags[k] = a.get("v", "")
            elif tag == "nd" and self.refs is not None:
                self.refs.append(a.get("ref"))
        elif d == 1:
            self.root_tag = tag

    def end(self, tag):
        self.depth -= 1

    def close(self):
        """What was read; the target lets go of it (lxml's parser context may outlive the parse in a reference
        cycle, and with the collector paused the records would stay alive with it)."""
        out = (self.nodes, self.ways, self.seen, self.root_tag)
        self.nodes, self.ways, self.tags, self.refs = [], [], None, None
        return out


def _streamable(data: bytes) -> bool:
    """Input whose start tags :data:`_START_TAG` finds exactly as libxml2 does: an ASCII-compatible encoding, no
    markup other than elements (no comment, CDATA, DOCTYPE or processing instruction after the declaration), no
    namespace declarations, and no lone carriage return (libxml2 counts it as a line break)."""
    decl = _DECL.match(data)
    if decl:
        enc = _DECL_ENCODING.search(decl.group(0))
        if enc and enc.group(1).lower() not in _ASCII_SAFE:
            return False
    elif data[:1] != b"<" and not data.startswith(b"\xef\xbb\xbf<"):
        return False
    body = decl.end() if decl else 0
    if data.find(b"<!", body) >= 0 or data.find(b"<?", body) >= 0 or data.find(b"xmlns", body) >= 0:
        return False
    return data.count(b"\r") == data.count(b"\r\n")


def stream_records(data: bytes, path: str) -> Optional[Records]:
    """Records of ``data`` read by libxml2's SAX interface (no tree), or ``None`` when the whole-tree reader must
    decide (see the module docstring).  The caller has refused empty input, a DOCTYPE in the prolog and NUL bytes.

    Entities: the input holds no DOCTYPE (so no entity declarations), so only XML's predefined entities and
    character references occur; the target parser resolves them (``resolve_entities``: without it, libxml2's SAX
    interface hands ``&amp;`` over as ``&#38;``)."""
    if not _streamable(data):
        return None
    opts = parser_options()
    opts["resolve_entities"] = True
    try:
        raw_nodes, raw_ways, seen, root_tag = etree.fromstring(data, etree.XMLParser(target=_Target(), **opts))
    except etree.XMLSyntaxError:
        return None
    if root_tag != "osm":
        return None
    ends = [mo.end() for mo in _START_TAG.finditer(data)]
    if len(ends) != seen:
        return None
    lines = []
    line, last = 1, 0
    for e in ends:                              # libxml2's line of an element: that of its start tag's ">"
        line += data.count(b"\n", last, e)
        last = e
        lines.append(line)
    nodes = [NodeRec(r[0], r[1], r[2], r[3], lines[r[4]], r[5]) for r in raw_nodes]
    ways = [WayRec(r[0], r[1], r[2], lines[r[3]]) for r in raw_ways]
    del raw_nodes, raw_ways
    root_line = 1 + data.count(b"\n", 0, data.find(b">", data.find(b"<osm")))

    def nd_line(w: int, k: int) -> Optional[int]:
        return records_from_tree(parse_osm_bytes(data, path)).nd_line(w, k)

    return Records(nodes, ways, root_line, nd_line)
