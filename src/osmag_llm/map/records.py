"""The loader's input: an OSM file's top-level ``<node>`` and ``<way>`` elements as plain records.

Two sources give the same records:

- :func:`records_from_tree` walks a parsed lxml tree (maps merged with observations, callers holding a tree);
- :func:`stream_records` reads the bytes without a tree: through the C++ model's XML reader (:mod:`.native`, the
  compiled module, where it is built) or libxml2's SAX interface (:func:`sax_records`: an lxml parser target, no
  element objects, each element's line from a scan of the bytes for the start tags): a 50,000-room map (49 MB)
  costs ~0.5 GB in all instead of the ~0.93 GB of its tree alone, and is read faster.  It answers ``None``
  for input it cannot read exactly (a comment, CDATA, DOCTYPE or processing instruction after the declaration, a
  namespace, a lone CR, a non-ASCII-compatible encoding) and for input the whole-tree reader must judge (a syntax
  error, any error libxml2 logs without raising it, such as an undeclared namespace prefix, a root that is not
  ``<osm>``), so every error message stays the one :func:`.xml_io.parse_osm_bytes` gives.

Lines are those of the ``>`` that ends each element's start tag, libxml2's ``sourceline``.  Past line 65,535 libxml2
keeps no line in its tree (16 bits) and reports the line where the element's next text ends; the streaming reader
counts the file's own lines there, as the C++ model does.

Records hold raw attribute strings; the loader validates them in its own order (all nodes, then all ways), so the
first error reported does not depend on the source.
"""
import re
from itertools import accumulate, islice, repeat
from typing import Callable, List, NamedTuple, Optional, Union

from lxml import etree

from . import native
from .xml_io import parse_osm_bytes, parser_options


class NodeRec(NamedTuple):
    id: Optional[str]
    lat: Union[str, float, None]   # the attribute's text; the compiled reader gives float(text) for a plain
    lon: Union[str, float, None]   # decimal in range (native.py), which the loader takes as it takes the text
    tags: dict
    line: Optional[int]
    xy: bool              # x and y attributes present (projected coordinates, refused with a clear error)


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
    return NodeRec(a.get("id"), a.get("lat"), a.get("lon"), tags, el.sourceline, "x" in a and "y" in a)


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


# The start tag of a <node> or <way>, to its closing ">" (attribute values may hold ">"; never "<"), as a group: a
# split keeps the tags.
_TAG_TO_END = rb"[^>\"']*(?:(?:\"[^\"]*\"|'[^']*')[^>\"']*)*>"   # a start tag's rest, to its closing ">"
_START_TAG = re.compile(rb"(<(?:node|way)(?=[\s/>])" + _TAG_TO_END + rb")")
_DECL = re.compile(rb"^(?:\xef\xbb\xbf)?<\?xml[^>]*?\?>")
_DECL_ENCODING = re.compile(rb"encoding\s*=\s*[\"']([^\"']*)[\"']")
_ASCII_SAFE = (b"utf-8", b"utf8", b"us-ascii", b"ascii")


def start_tag_lines(data: bytes) -> List[int]:
    """The line of each <node> / <way> start tag's ">" (libxml2's line of an element), in file order: the bytes
    split at the start tags (kept), and the line breaks of the pieces summed, all in C (a loop over 300,000 matches
    took ~0.1 s more at 50,000 rooms)."""
    pieces = _START_TAG.split(data)          # before tag 0, tag 0, before tag 1, tag 1, ..., after the last
    ends = accumulate(map(bytes.count, pieces, repeat(b"\n")))
    return [1 + n for n in islice(ends, 1, len(pieces) - 1, 2)]


_new = tuple.__new__      # a NodeRec / WayRec without NamedTuple's Python-level __new__ (300,000 per 50k rooms)


class _Target:
    """lxml parser target: NodeRec / WayRec of the root's <node> / <way> children; ``lines[k]``: the line of the
    k-th <node> / <way> start tag (any depth), from :data:`_START_TAG`; ``seen`` counts them here (the caller
    checks that both counts agree)."""

    def __init__(self, lines: List[int]):
        self.lines = lines
        self.nlines = len(lines)
        self.depth = 0
        self.seen = 0
        self.nodes = []  # type: List[NodeRec]
        self.ways = []  # type: List[WayRec]
        self.tags = None  # type: Optional[dict]
        self.refs = None  # type: Optional[list]
        self.root_tag = None

    def start(self, tag, a):
        d = self.depth = self.depth + 1
        if d == 3:                                  # most elements: a <tag> or <nd> of a node or way
            tags = self.tags
            if tags is not None:
                if tag == "tag":
                    k = a.get("k")
                    if k is not None:
                        tags[k] = a.get("v", "")
                    return
                if tag == "nd":
                    if self.refs is not None:
                        self.refs.append(a.get("ref"))
                    return
        if tag == "node" or tag == "way":
            k = self.seen
            self.seen = k + 1
            if d != 2:
                return                              # nested in another element: not read (as findall)
            line = self.lines[k] if k < self.nlines else None
            self.tags = {}
            if tag == "node":
                self.refs = None
                self.nodes.append(_new(NodeRec, (a.get("id"), a.get("lat"), a.get("lon"), self.tags, line,
                                                 "x" in a and "y" in a)))
            else:
                self.refs = []
                self.ways.append(_new(WayRec, (a.get("id"), self.tags, self.refs, line)))
        elif d == 2:
            self.tags = None
        elif d == 1:
            self.root_tag = tag

    def end(self, tag):
        self.depth -= 1

    def close(self):
        """What was read; the target lets go of it (lxml's parser context may outlive the parse in a reference
        cycle, and with the collector paused the records would stay alive with it)."""
        out = (self.nodes, self.ways, self.seen, self.root_tag)
        self.nodes, self.ways, self.tags, self.refs, self.lines = [], [], None, None, []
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
    """Records of ``data`` read without a tree, or ``None`` when the whole-tree reader must decide (see the module
    docstring).  The caller has refused empty input, a DOCTYPE in the prolog and NUL bytes.

    Read by the C++ model's XML reader where the compiled module is there (:mod:`.native`; it accepts the language
    of libxml2 and declines the rest), else by :func:`sax_records`."""
    if not _streamable(data):
        return None
    got = native.read(data, NodeRec, WayRec)
    if got is None:
        return sax_records(data, path)
    return Records(got[0], got[1], _root_line(data), _nd_line_reader(data, path))


def _root_line(data: bytes) -> int:
    return 1 + data.count(b"\n", 0, data.find(b">", data.find(b"<osm")))


# Any start tag, to its closing ">" (as _START_TAG): streamable input holds nothing else that starts with "<" and a
# name character (no comment, CDATA, PI or DOCTYPE after the declaration, "<" never unescaped in a value).
_ANY_START_TAG = re.compile(rb"<[A-Za-z_:\x80-\xff]" + _TAG_TO_END)


def _nd_line_reader(data: bytes, path: str) -> Callable[[int, int], Optional[int]]:
    """nd_line of streamable ``data``: the element found in the tree, its line counted in the bytes (libxml2's
    ``sourceline`` is not the start tag's past line 65,535): its start tag is the n-th of the file, n its place in
    document order."""
    def nd_line(w: int, k: int) -> Optional[int]:
        root = parse_osm_bytes(data, path).getroot()
        el = root.findall("way")[w].findall("nd")[k]
        n = next(i for i, e in enumerate(root.iter()) if e is el)
        decl = _DECL.match(data)
        m = next(islice(_ANY_START_TAG.finditer(data, decl.end() if decl else 0), n, None), None)
        return el.sourceline if m is None else 1 + data.count(b"\n", 0, m.end() - 1)
    return nd_line


def sax_records(data: bytes, path: str) -> Optional[Records]:
    """Records of streamable ``data`` (:func:`stream_records`) read by libxml2's SAX interface, or ``None``.

    Entities: the input holds no DOCTYPE (so no entity declarations), so only XML's predefined entities and
    character references occur; the target parser resolves them (``resolve_entities``: without it, libxml2's SAX
    interface hands ``&amp;`` over as ``&#38;``)."""
    lines = start_tag_lines(data)
    opts = parser_options()
    opts["resolve_entities"] = True
    parser = etree.XMLParser(target=_Target(lines), **opts)
    try:
        nodes, ways, seen, root_tag = etree.fromstring(data, parser)
    except etree.XMLSyntaxError:
        return None
    if any(e.level >= etree.ErrorLevels.ERROR for e in parser.error_log):
        return None       # e.g. an undeclared namespace prefix: logged, not raised, by a target parser
    if root_tag != "osm" or seen != len(lines):
        return None
    return Records(nodes, ways, _root_line(data), _nd_line_reader(data, path))
