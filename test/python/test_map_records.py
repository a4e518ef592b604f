"""The Python loader's two readers (osmag_llm.map.records, issue #13 "Scale"): the streaming one (SAX, no tree) and
the whole-tree one give the same model, warnings and lines; the streaming one declines what it cannot read exactly;
the tree is parsed only when an editor asks for it."""
import math
import os
import random

import pytest

from osmag_llm.map import MapError, build_map, load_map, load_map_bytes
from osmag_llm.map.canonical import dump_model
from osmag_llm.map.geo import LocalTangentPlane, geodetic_to_ecef
from osmag_llm.map.records import start_tag_lines, stream_records
from osmag_llm.map.xml_io import parse_osm_bytes
from test_map_agreement import DUMP, _cpp_warnings

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEMO = os.path.join(REPO, "maps", "demo_building.osm")
WARNED = os.path.join(REPO, "test", "data", "maps", "geometry_warnings.osm")


def _everything(m):
    d = dump_model(m)
    d["warnings"] = [str(w) for w in m.warnings]
    d["lines"] = ([(k, n.line) for k, n in m.nodes.items()] + [(k, a.line) for k, a in m.areas.items()]
                  + [(k, p.line) for k, p in m.passages.items()] + [(k, s.line) for k, s in m.semantic_nodes.items()])
    d["tags"] = [(k, n.tags) for k, n in m.nodes.items()] + [(k, a.tags) for k, a in m.areas.items()]
    return d


def _whole(data, path="<bytes>"):
    """The model as the whole-tree reader builds it."""
    try:
        return _everything(build_map(parse_osm_bytes(data, path), path, data))
    except MapError as e:
        return "error: %s" % e


def _streamed(data, path="<bytes>"):
    try:
        return _everything(load_map_bytes(data, path))
    except MapError as e:
        return "error: %s" % e


def _variants():
    base = open(DEMO, "rb").read()
    warned = open(WARNED, "rb").read()
    return {
        "demo": base, "warnings": warned,
        "crlf": base.replace(b"\n", b"\r\n"),
        "multi-line start tags": base.replace(b"<node ", b"<node\n   ").replace(b"' ", b"'\n "),
        "> and entities in values": base.replace(b"k='name' v='", b"k='name' v='a>b R&amp;D &lt;x&gt; &#38; &#x41; "
                                                                   b"\t&#9;x\n"),
        "bounds and a relation": base.replace(b"<node ", b"<bounds minlat='1'/><node ", 1).replace(
            b"</osm>", b"<relation id='5'><member type='way' ref='1'/><tag k='name' v='r'/>"
                       b"<node id='888' lat='0' lon='0'/></relation></osm>"),
        "a node inside a way": base.replace(b"</way>", b"<node id='777' lat='1' lon='1'/></way>", 1),
        "tags without k or v": base.replace(b"<tag k=", b"<tag kk=", 3).replace(b" v=", b" vv=", 3),
        "a missing node": base.replace(b"<nd ref='", b"<nd ref='999999", 1),
        "an nd without ref": base.replace(b"<nd ref=", b"<nd xref=", 1),
        "a node without id": base.replace(b"<node id=", b"<node xid=", 1),
        "not well-formed": base.replace(b"</way>", b"</wayy>", 1),
        # namespace errors libxml2 logs without raising them (a target parser then finishes the parse)
        "undeclared prefix": base.replace(b"</osm>", b"<a:b/></osm>"),
        "bad qualified name": base.replace(b"<osm ", b"<osm a:='1' ", 1),
        "root not osm": base.replace(b"<osm", b"<osmx").replace(b"</osm>", b"</osmx>"),
        "osm inside another root": base.replace(b"<osm", b"<foo><osm").replace(b"</osm>", b"</osm></foo>"),
        # declined by the streaming reader (the whole-tree reader decides):
        "comment": base.replace(b"<node ", b"<!-- <node id='99'/> --><node ", 1),
        "processing instruction": base.replace(b"<node ", b"<?foo bar?><node ", 1),
        "namespace": base.replace(b"<osm ", b"<osm xmlns='urn:x' ", 1),
        "lone CR": base.replace(b"\n", b"\r"),
        "latin-1": base.replace(b"encoding='UTF-8'", b"encoding='ISO-8859-1'"),
        "utf-16": base.decode().replace("encoding='UTF-8'", "encoding='UTF-16'").encode("utf-16"),
    }


@pytest.mark.parametrize("name", sorted(_variants()))
def test_streaming_and_whole_tree_readers_agree(name):
    data = _variants()[name]
    assert _streamed(data) == _whole(data)


def test_streaming_reader_declines_what_it_cannot_read_exactly():
    v = _variants()
    for name in ("comment", "processing instruction", "namespace", "lone CR", "latin-1", "utf-16", "not well-formed",
                 "root not osm", "osm inside another root", "undeclared prefix", "bad qualified name"):
        assert stream_records(v[name], name) is None, name
    for name in ("demo", "crlf", "multi-line start tags", "> and entities in values", "bounds and a relation",
                 "a node inside a way"):
        assert stream_records(v[name], name) is not None, name


def mutants(base, n, seed):
    """``n`` random mutations of ``base``: truncated, bytes flipped, markup / references / bytes inserted, quotes
    swapped."""
    rng = random.Random(seed)
    for _ in range(n):
        b = bytearray(base)
        k = rng.randrange(4)
        if k == 0:
            b = b[:rng.randrange(len(b))]
        elif k == 1:
            for _ in range(rng.randint(1, 4)):
                b[rng.randrange(len(b))] = rng.choice(b"<>'\"&=\n\t /x0:")
        elif k == 2:
            i = rng.randrange(len(b))
            b[i:i] = rng.choice([b"<", b"'", b"&", b"&amp;", b"&#38;", b"&#x41;", b"&#0;", b"&bogus;", b"\t", b"\n",
                                 b"<nd ref='1'/>", b"<tag k='level' v='2'/>", b"<tag v='x'/>", b"<a:b/>",
                                 b"<node id='9' lat='1' lon='2'/>", b"</node>", b"<way>", b"\xc3\xa9", b"\xff",
                                 b" k='dup'"])
        else:
            i = rng.randrange(len(b))
            j = min(len(b), i + rng.randrange(200))
            b[i:j] = b[i:j].replace(b"'", b'"')
        yield bytes(b)


def test_mutated_maps_agree():
    """Random byte mutations of the demo map (truncation, flipped bytes, inserted markup): same model or the same
    error from both readers."""
    base = open(DEMO, "rb").read()
    streamed = 0
    for data in mutants(base, 200, 7):
        try:
            parse_osm_bytes(data)
        except MapError:
            continue
        streamed += stream_records(data, "m") is not None
        assert _streamed(data) == _whole(data)
    assert streamed >= 20


def test_lines_past_65535_are_the_files_lines(tmp_path):
    """libxml2 keeps a tree element's line in 16 bits and, past 65,535, reports the line where the next text ends
    (a node on line 70,003 read as 70,004).  The streaming reader counts the file's own lines, as the C++ model
    does."""
    base = open(WARNED, "rb").read()
    i = base.index(b"<way")
    data = base[:i] + b"\n" * 70000 + base[i:]
    m = load_map_bytes(data)
    text = data.decode()
    for w in m.warnings:
        way = w.element.split()[1]
        pos = text.index("<way id='%s'" % way)
        assert w.line == text.count("\n", 0, text.index(">", pos)) + 1 > 70000, str(w)
    p = tmp_path / "tall.osm"
    p.write_bytes(data)
    if DUMP is not None:
        assert [w["line"] for w in _cpp_warnings(str(p))] == [w.line for w in m.warnings]


@pytest.mark.parametrize("native_flag", ["1", "0"])
def test_a_bad_reference_past_65535_names_its_nd_line(tmp_path, monkeypatch, native_flag):
    """The message of a way's missing node names the <nd>'s own line past 65,535 too (it was libxml2's line of the
    next text's end), with and without the compiled reader, as the C++ model does."""
    monkeypatch.setenv("OSMAG_NATIVE", native_flag)
    base = open(WARNED, "rb").read()
    i = base.index(b"<way")
    j = base.index(b"<nd ref='", base.index(b"<way", i + 1))      # the second way's first <nd>
    data = base[:i] + b"\n" * 70000 + base[i:j] + b"<nd ref='no_such_node' />\n    " + base[j:]
    want = data.count(b"\n", 0, data.index(b"no_such_node")) + 1
    with pytest.raises(MapError) as e:
        load_map_bytes(data)
    assert "references node no_such_node" in str(e.value) and e.value.line == want > 70000, str(e.value)
    p = tmp_path / "tall.osm"
    p.write_bytes(data)
    if DUMP is not None:
        import subprocess
        r = subprocess.run([DUMP, str(p)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        assert ":%d:" % want in r.stderr, r.stderr


def test_start_tag_lines_count_to_each_start_tags_end():
    """The line of each <node> / <way> start tag is that of its closing ">" (the tag may span lines, and values may
    hold ">" and line breaks); names that only begin with node / way are not start tags of either."""
    data = (b"<osm>\n<node id='1'\n lat='1' lon='2'/>\n<nodes/>\n<way\nid='w' v='a>\nb'>\n<nd ref='1'/>\n"
            b"</way><waypoint/><node id='2' lat='1' lon='2'>\n\n</node></osm>\n")
    assert start_tag_lines(data) == [3, 7, 9]      # node 1: line 3; the way's ">" after "b'": 7; node 2: 9
    assert start_tag_lines(b"") == [] and start_tag_lines(b"<osm/>") == []
    demo = open(WARNED, "rb").read()
    assert len(start_tag_lines(demo)) == demo.count(b"<node ") + demo.count(b"<way ")


def test_the_tree_is_parsed_on_first_use_only():
    m = load_map(DEMO)
    assert m._tree is None and m._tree_data            # a 50,000-room tree costs ~0.9 GB: not kept by a load
    root = m.tree.getroot()
    assert root.tag == "osm" and m.tree is m.tree and not m._tree_data
    assert len(root.findall("way")) == len(m.areas) + len(m.passages) + len(m.furniture)


def test_forward_many_is_geodetic_to_ecef_rotated():
    """forward_many inlines geodetic_to_ecef (the hot loop of a load): the same arithmetic, bit for bit."""
    rng = random.Random(3)
    for lat0, lon0 in ((31.1795, 121.591), (0.0, 0.0), (-89.9, 179.9), (89.99, -180.0)):
        ltp = LocalTangentPlane(lat0, lon0)
        ox, oy, oz = geodetic_to_ecef(lat0, lon0)
        sl, cl = math.sin(math.radians(lon0)), math.cos(math.radians(lon0))
        sp, cp = math.sin(math.radians(lat0)), math.cos(math.radians(lat0))
        pts = [(max(-90.0, min(90.0, lat0 + rng.uniform(-1, 1))), max(-180.0, min(180.0, lon0 + rng.uniform(-1, 1))))
               for _ in range(2000)] + [(90.0, 180.0), (-90.0, -180.0), (0.0, 0.0)]
        want = []
        for lat, lon in pts:
            x, y, z = geodetic_to_ecef(lat, lon)
            dx, dy, dz = x - ox, y - oy, z - oz
            want.append((-sl * dx + cl * dy, -sp * cl * dx - sp * sl * dy + cp * dz))
        assert ltp.forward_many(pts) == want
        assert [ltp.forward(*p) for p in pts[:50]] == want[:50]
