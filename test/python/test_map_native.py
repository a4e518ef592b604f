"""The map model's compiled helpers (osmag_llm.map.native, src/lib/map/py_native.cpp; issue #13 "Scale"): built for
the ROS Python beside the C++ tools, and the same to the bit as the pure-Python model they stand in for: the records
of the C++ model's XML reader equal lxml's (or it declines, and never accepts what lxml refuses), the models loaded
with and without the module are equal, and the stable ids, the ENU coordinates and the ring
crossings are Python's."""
import glob
import math
import os
import re
import random
import struct
import subprocess
import sys

import pytest

from osmag_llm.map import MapError, load_map_bytes, native
from osmag_llm.map import records as R
from osmag_llm.map.checks import CROSS_TOL, SMALL_RING, self_intersects
from osmag_llm.map.geo import LocalTangentPlane
from osmag_llm.map.stable_id import assign_ids
from osmag_llm.map.xml_io import check_osm_bytes, parse_osm_bytes
from osmag_llm.resources import find_binary
from test_map_records import _everything, _variants, mutants

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEMO = os.path.join(REPO, "maps", "demo_building.osm")
SHARED = os.path.join(REPO, "..", "shared", "maps")

needs_module = pytest.mark.skipif(native.module() is None, reason="osmag_map_native is not built for this Python")


def test_the_module_is_built_for_the_ros_python_and_the_test_venv():
    """Where catkin built the C++ tools, it built the module for the ROS Python (/usr/bin/python3, or a venv of
    it) and for the Python 3.8 test venv (tools/setup.sh): the Python loader must not silently lose it."""
    if find_binary("osmag_dump") is None:
        pytest.skip("the C++ tools are not built")
    venv38 = os.path.join(REPO, ".ws", "venv38")
    if os.path.realpath(sys.base_prefix) != "/usr" and os.path.realpath(sys.prefix) != os.path.realpath(venv38):
        pytest.skip("neither the ROS Python nor .ws/venv38 (%s)" % sys.prefix)
    assert native.module() is not None


def _sax_or_tree(data):
    """The records the pure-Python reader gives (the SAX pass, else the whole tree), or "error"."""
    got = R.sax_records(data, "m")
    if got is not None:
        return got
    try:
        return R.records_from_tree(parse_osm_bytes(data, "m"))
    except MapError:
        return "error"


_PLAIN = re.compile(r"[+-]?[0-9]+(\.[0-9]+)?\Z")


def _coords_as_read(rec):
    """lxml's record as the C++ reader gives it: lat / lon as float(text) when the text is a plain decimal (at
    most 63 characters) within [-90, 90] / [-180, 180], else the text."""
    def as_read(text, limit):
        if text is not None and len(text) < 64 and _PLAIN.match(text) and -limit <= float(text) <= limit:
            return float(text)
        return text
    return rec._replace(lat=as_read(rec.lat, 90.0), lon=as_read(rec.lon, 180.0))


def _agree(data):
    """Checks the C++ reader on one input as the loader calls it: "read" (the same records as lxml), "declined"
    (lxml reads it, the C++ reader leaves it to lxml), "error" (both refuse) or "skipped" (never reaches it)."""
    try:
        check_osm_bytes(data, "m")
    except MapError:
        return "skipped"
    if not R._streamable(data):
        return "skipped"
    got = native.read(data, R.NodeRec, R.WayRec)
    want = _sax_or_tree(data)
    if want == "error":
        assert got is None
        return "error"
    if got is None:
        return "declined"
    nodes, ways = got
    assert [_coords_as_read(n) for n in want.nodes] == nodes and ways == want.ways
    assert [(repr(n.lat), repr(n.lon)) for n in nodes] == [(repr(n.lat), repr(n.lon)) for n in
                                                           map(_coords_as_read, want.nodes)]   # -0.0 too
    assert all(type(n) is R.NodeRec for n in nodes) and all(type(w) is R.WayRec for w in ways)
    return "read"


@needs_module
@pytest.mark.parametrize("name", sorted(_variants()))
def test_records_of_the_variants_are_lxmls(name):
    assert _agree(_variants()[name]) != "declined"


@needs_module
def test_records_of_mutated_maps_are_lxmls_or_declined():
    """Random mutations of the demo map: the C++ reader reads what lxml reads, the same records, and declines
    every input lxml refuses (the loader then reports lxml's error)."""
    base = open(DEMO, "rb").read()
    seen = [_agree(d) for d in mutants(base, 400, 11)]
    assert seen.count("declined") == 0          # the C++ reader accepts libxml2's language, no less
    assert seen.count("read") >= 60 and seen.count("error") >= 100


@needs_module
def test_records_of_every_map_here_are_lxmls():
    paths = [DEMO] + sorted(glob.glob(os.path.join(REPO, "test", "data", "**", "*.osm"), recursive=True))
    paths += sorted(glob.glob(os.path.join(SHARED, "*.osm")))
    seen = []
    for p in paths:
        with open(p, "rb") as f:
            seen.append(_agree(f.read()))
    assert seen.count("read") >= 10 and seen.count("declined") == 0


def _both(data, monkeypatch):
    out = []
    for flag in ("1", "0"):
        monkeypatch.setenv(native.ENV, flag)
        try:
            out.append(_everything(load_map_bytes(data)))
        except MapError as e:
            out.append("error: %s" % e)
    monkeypatch.delenv(native.ENV)
    return out


@needs_module
def test_models_with_and_without_the_module_are_equal(monkeypatch, tmp_path):
    """The whole model (ids, coordinates, warnings, lines, tags) of a 2,000-room synthetic building by name and
    by id, the demo map and the shared maps, loaded with the module and without it."""
    datas = []
    for refs in ("name", "id"):
        out = tmp_path / ("b_%s.osm" % refs)
        subprocess.run([sys.executable, os.path.join(REPO, "bench", "make_bench_map.py"), str(out), "--rooms", "2000",
                        "--levels", "2", "--refs", refs], check=True, stdout=subprocess.DEVNULL)
        datas.append(out.read_bytes())
    datas.append(open(DEMO, "rb").read())
    for p in sorted(glob.glob(os.path.join(SHARED, "*.osm"))):
        with open(p, "rb") as f:
            datas.append(f.read())
    for data in datas:
        with_module, without = _both(data, monkeypatch)
        assert with_module == without


@needs_module
@pytest.mark.parametrize("text", ["31.17951803873", "+31.17951803873", "-0.0", "0031.5", "31", "31.", ".5", " 31.5",
                                  "31.5 ", "3_1.5", "3.1e1", "nan", "inf", "-90", "90.0000000000001", "-90.0",
                                  "31.179518038730000000000000000001", "0." + "0" * 25 + "1", "\u0663\u0661.5",
                                  "9007199254740993.0", "abc", ""])
def test_odd_coordinate_texts_load_as_without_the_module(text, monkeypatch):
    """A node's lat (and, scaled, its lon) written in every way Python's float() reads or refuses: the model, or
    the error message quoting the text, is the same with the module (which reads plain decimals in range as
    floats) and without it, to the bit."""
    base = open(DEMO, "rb").read()
    data = base.replace(b"lat='31.17951803873' lon='121.59102098088'",
                        ("lat='%s' lon='%s'" % (text, text.replace("31", "121").replace("-9", "-18")
                                                .replace("90.", "180."))).encode("utf-8"), 1)
    assert data != base
    with_module, without = _both(data, monkeypatch)
    assert with_module == without
    if not isinstance(with_module, str):
        coords = []
        for flag in ("1", "0"):
            monkeypatch.setenv(native.ENV, flag)
            n = load_map_bytes(data).nodes["-1001"]
            coords.append((repr(n.lat), repr(n.lon), repr(n.x), repr(n.y)))
        assert coords[0] == coords[1]


@needs_module
@pytest.mark.parametrize("size", [1200000, 10000001])
def test_huge_values_and_names_are_lxmls_to_judge(size, monkeypatch):
    """libxml2 refuses a start tag reaching about 10 MB into its buffer, a value over 10,000,000 bytes and a name
    over 50,000 (Debian's; the lxml wheel of the 3.8 venv takes the long value): the module leaves values over 1 MB,
    and the names the C++ reader refuses, to lxml, so the model or the error is the one lxml gives without it."""
    base = open(DEMO, "rb").read()
    data = base.replace(b"<tag k='name' v='root' />", b"<tag k='name' v='root' /><tag k='big' v='%s' />"
                        % (b"v" * size), 1)
    assert data != base
    with_module, without = _both(data, monkeypatch)
    assert with_module == without
    long_name = base.replace(b"<tag k='name' v='root' />", b"<tag k='name' v='root' /><%s/>" % (b"n" * 50001), 1)
    with_module, without = _both(long_name, monkeypatch)
    assert with_module == without


@needs_module
def test_an_error_is_lxmls_with_the_module(monkeypatch):
    base = open(DEMO, "rb").read()
    for bad in (base.replace(b"</way>", b"</wayy>", 1), base.replace(b"</osm>", b"<a:b/></osm>"),
                base.replace(b"<node id=", b"<node xid=", 1), base[:len(base) // 2]):
        with_module, without = _both(bad, monkeypatch)
        assert with_module == without
        if bad is not base:
            assert with_module.startswith("error: ") or bad.count(b"xid")


@needs_module
def test_stable_ids_are_pythons(monkeypatch):
    """assign_ids through the C++ model and in Python: the same ids, for keys that repeat (-2, -3 in element id
    order: ids numeric, padded, signed, with '_' or white space, or text) and 60,000 distinct keys (about 100 of
    them share six digits and grow)."""
    rng = random.Random(13)
    ids = ["%d" % i for i in range(-30, 30)] + ["007", "+5", " 12", "1_000", "12\t", "x", "", "a1", "-0", "00",
                                                 "\x1c3", "1__0", "9" * 30, "-" + "9" * 25]
    cases = []
    for _ in range(40):
        n = rng.randrange(65, 400)
        eids = rng.sample(ids + ["w%d" % k for k in range(1000)], n)
        keys = {e: "k%d" % rng.randrange(n // 3) for e in eids}
        cases.append((keys, {e: rng.choice("ovr") for e in eids}))
    big = {"%d" % -k: "area|r%d|1|%.7f,%.7f" % (k, rng.uniform(31, 32), rng.uniform(121, 122)) for k in range(60000)}
    cases.append((big, dict.fromkeys(big, "r")))
    for keys, prefixes in cases:
        fast = assign_ids(keys, prefixes)
        monkeypatch.setenv(native.ENV, "0")
        slow = assign_ids(keys, prefixes)
        monkeypatch.delenv(native.ENV)
        assert fast == slow
    assert max(len(v) for v in fast.values()) > 7          # the big case grew some ids


def _rings(rng):
    """Rings of 0-40 vertices: random (most cross), star-shaped (none cross), on a coarse grid (touching and
    collinear edges, repeated vertices), and one vertex moved off a rectangle's edge by about the tolerance."""
    out = [[], [(0.0, 0.0)], [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]]
    for _ in range(3000):
        n = rng.randrange(4, 41)
        kind = rng.randrange(4)
        if kind == 0:
            out.append([(rng.uniform(-10, 10), rng.uniform(-10, 10)) for _ in range(n)])
        elif kind == 1:
            angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(n))
            out.append([(math.cos(t) * rng.uniform(1, 5), math.sin(t) * rng.uniform(1, 5)) for t in angles])
        elif kind == 2:
            out.append([(float(rng.randrange(4)), float(rng.randrange(4))) for _ in range(n)])
        else:
            eps = rng.choice([0.0, 5e-7, 1e-6, 2e-6, -2e-6])
            out.append([(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, eps), (0.0, 1.0)][:max(4, min(n, 5))])
    return out


@needs_module
def test_ring_crossings_are_pythons():
    rings = _rings(random.Random(17))
    want = [self_intersects(r) for r in rings]
    assert native.self_intersecting(rings, CROSS_TOL, SMALL_RING) == want
    assert 300 < sum(want) < len(want) - 300          # both answers are common


@needs_module
def test_enu_is_pythons_to_the_bit(monkeypatch):
    """forward_many through the module and in Python: the same floats, bit for bit (ids, grids and the C++
    agreement depend on the coordinates), at origins over the globe and at the range's ends."""
    rng = random.Random(9)
    for lat0, lon0 in ((31.1795, 121.591), (0.0, 0.0), (-89.9, 179.9), (89.99, -180.0), (45.0, -73.5)):
        ltp = LocalTangentPlane(lat0, lon0)
        pts = [(rng.uniform(-90, 90), rng.uniform(-180, 180)) for _ in range(3000)]
        pts += [(lat0 + rng.uniform(-1e-3, 1e-3), lon0 + rng.uniform(-1e-3, 1e-3)) for _ in range(3000)]
        pts += [(90.0, 180.0), (-90.0, -180.0), (0.0, 0.0), (1e-310, -1e-310), (45, 90), (lat0, lon0)]
        fast = ltp.forward_many(pts)
        monkeypatch.setenv(native.ENV, "0")
        slow = ltp.forward_many(pts)
        monkeypatch.delenv(native.ENV)
        assert fast == slow
        assert [struct.pack("<dd", *p) for p in fast] == [struct.pack("<dd", *p) for p in slow]   # -0.0 too
    consts = (1.0, 2.0, 3.0, 0.5, 0.5, 0.5, 0.5, 6378137.0, 0.0066)
    for bad in (float("nan"), float("inf"), -float("inf")):
        assert native.enu_many([(0.0, 0.0)] * 70 + [(bad, 0.0)], consts) is None
    with pytest.raises(ValueError):               # what Python says, through the fallback
        ltp.forward_many([(0.0, 0.0)] * 70 + [(float("inf"), 0.0)])


@needs_module
def test_bad_arguments_are_type_errors():
    mod = native.module()
    with pytest.raises(TypeError):
        mod.read(b"<osm/>", dict, R.WayRec)
    with pytest.raises(TypeError):
        mod.read("<osm/>", R.NodeRec, R.WayRec)
    assert mod.read(b"<osm", R.NodeRec, R.WayRec) is None
    with pytest.raises(TypeError):
        mod.assign_ids(["1", "2"], ["a"], ["r", "r"])
    with pytest.raises(TypeError):
        mod.assign_ids(["1"], [1], ["r"])
    with pytest.raises(TypeError):
        mod.self_intersecting([[(1.0, 2.0, 3.0)] * 4], 1e-6, 8)
    with pytest.raises(TypeError):
        mod.self_intersecting([((0.0, 0.0),) * 4], 1e-6, 8)
    with pytest.raises(TypeError):
        mod.enu_many([(1.0,)], (0.0,) * 9)
    with pytest.raises(TypeError):
        mod.enu_many([("1", 2.0)], (0.0,) * 9)
    with pytest.raises(TypeError):
        mod.enu_many([(1.0, 2.0)], (0.0,) * 8)


def test_switched_off_by_the_environment(monkeypatch):
    monkeypatch.setenv(native.ENV, "0")
    assert native.module() is None
    assert native.read(b"<osm/>", R.NodeRec, R.WayRec) is None
    assert native.enu_many([(0.0, 0.0)], (0.0,) * 9) is None and native.assign_ids(["1"], ["k"], ["r"]) is None
    assert native.self_intersecting([], 1e-6, 8) is None
