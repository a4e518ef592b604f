"""Hardening of the map models (issue #13): deep trees, non-regular files, trailing bytes, geometry warnings."""
import os
import subprocess
import sys
import time

import pytest

from conftest import REPO
from hostile_maps import nested_map
from osmag_llm.map import MapError, load_map
from osmag_llm.map.canonical import dump_model
from test_map_agreement import DUMP, assert_models_agree, needs_cpp, _cpp_model

OSMAG = os.path.join(REPO, "scripts", "osmag")
DEEP = int(os.environ.get("OSMAG_DEEP_MAP", "5000"))  # 100000 passes too (about 15 s per model): OSMAG_DEEP_MAP


@pytest.fixture(scope="module")
def deep_map(tmp_path_factory):
    p = tmp_path_factory.mktemp("deep") / "deep.osm"
    p.write_text(nested_map(DEEP))
    return str(p)


def test_deep_tree_loads_in_linear_time(deep_map):
    # before: RecursionError in `osmag strip` at 1,000 levels; the cycle check walked every chain (quadratic:
    # minutes at 20,000) and levels were inherited only 64 levels down
    t = time.monotonic()
    m = load_map(deep_map)
    assert time.monotonic() - t < 20
    assert len(m.areas) == DEEP
    deepest = m.areas[str(1000000 + DEEP - 1)]
    assert deepest.parent == str(1000000 + DEEP - 2) and deepest.levels == ["1"]
    assert len(m.ancestors(deepest.id)) == DEEP - 1


def test_deep_tree_strip_and_retrieve_do_not_raise(deep_map):
    r = subprocess.run([sys.executable, OSMAG, "strip", deep_map], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=60)
    assert r.returncode == 0, r.stderr.decode()[-2000:]
    text = r.stdout.decode()
    assert text.count("\n") >= DEEP and "a%d" % (DEEP - 1) in text
    assert max(len(x) for x in text.splitlines()) < 400   # indentation is bounded: output linear in the map


def test_deep_tree_retriever_does_not_raise(tmp_path):
    # before: Retriever.retrieve raised RecursionError while building the prompt's simplified map (parents first
    # in the file, so that the old level inheritance kept every area on level 1)
    deep_map = str(tmp_path / "deep_parents_first.osm")
    with open(deep_map, "w") as f:
        f.write(nested_map(DEEP, deepest_first=False))
    from osmag_llm.retrieval.config import RetrievalConfig
    from osmag_llm.retrieval.retriever import Retriever
    # port 9 refuses at once; the request's time bound also covers building the body (the one-stage prompt of 5,000
    # nested areas), which took over 0.5 s on a slow host: 5 s keeps "cannot reach" the only possible failure
    cfg = RetrievalConfig.from_dict({"backend": "openai", "fallback": False, "response_cache": False,
                                     "chat": {"base_url": "http://127.0.0.1:9/v1", "timeout_s": 5.0,
                                              "max_retries": 0}})
    for mode in ("one_stage", "two_stage"):
        res = Retriever(load_map(deep_map), cfg).retrieve("a cup", mode=mode)
        assert res.outcome_name == "BACKEND_ERROR" and "cannot reach" in res.message, res.message


@needs_cpp
def test_deep_tree_cpp_agrees(deep_map):
    t = time.monotonic()
    cc = _cpp_model(deep_map)
    assert time.monotonic() - t < 30
    assert_models_agree(dump_model(load_map(deep_map)), cc)


# ---------------------------------------------------------------------------------------------------- file kinds
def _fifo(tmp_path):
    p = str(tmp_path / "map.osm")
    os.mkfifo(p)
    return p


def test_fifo_is_refused_without_blocking(tmp_path):
    # before: open() of a FIFO with no writer blocked forever (osmag info, osmag_dump, the map server's reload)
    p = _fifo(tmp_path)
    with pytest.raises(MapError) as ei:
        load_map(p)
    assert "not a regular file (a FIFO)" in str(ei.value) and p in str(ei.value)
    with pytest.raises(MapError) as ei:
        load_map(str(tmp_path))
    assert "not a regular file (a directory)" in str(ei.value)
    r = subprocess.run([sys.executable, OSMAG, "info", p], stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30)
    assert r.returncode == 1 and "not a regular file (a FIFO)" in r.stderr.decode()
    assert "Traceback" not in r.stderr.decode()


@needs_cpp
def test_fifo_is_refused_by_cpp(tmp_path):
    p = _fifo(tmp_path)
    r = subprocess.run([DUMP, p], stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30)
    err = r.stderr.decode()
    assert r.returncode == 1 and err == "osmag_dump: error: %s: not a regular file (a FIFO): osmAG maps are read " \
        "from regular files only\n" % p


def test_nul_after_root_is_refused_by_both(tmp_path):
    # before: Python loaded a file with a NUL after </osm> (libxml2 stops at the NUL), C++ refused it
    src = os.path.join(REPO, "test", "data", "maps", "two_rooms.osm")
    with open(src, "rb") as f:
        data = f.read()
    p = tmp_path / "nul.osm"
    p.write_bytes(data + b"\0\n")
    with pytest.raises(MapError) as ei:
        load_map(str(p))
    assert "invalid character value 0x0" in str(ei.value) and ei.value.line == data.count(b"\n") + 1
    if DUMP is not None:
        r = subprocess.run([DUMP, str(p)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30)
        assert r.returncode == 1 and "%s:%d: not well-formed XML" % (p, ei.value.line) in r.stderr.decode()


def test_a_nul_is_the_error_before_bad_utf8_in_both(tmp_path):
    # before: C++ checked the UTF-8 first ("not proper UTF-8", line 11), Python the NUL ("invalid character value
    # 0x0", line 13): the same file, two errors
    src = os.path.join(REPO, "test", "data", "maps", "two_rooms.osm")
    with open(src, "rb") as f:
        data = f.read()
    lines = data.split(b"\n")
    lines[3] = lines[3] + b"<!-- \xff -->"
    data = b"\n".join(lines) + b"\0\n"
    p = tmp_path / "nul_utf8.osm"
    p.write_bytes(data)
    with pytest.raises(MapError) as ei:
        load_map(str(p))
    assert str(ei.value).endswith("not well-formed XML: invalid character value 0x0") and ei.value.line == data.count(
        b"\n")
    if DUMP is not None:
        r = subprocess.run([DUMP, str(p)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30)
        assert r.returncode == 1 and r.stderr.decode() == "osmag_dump: error: %s\n" % ei.value


# ---------------------------------------------------------------------------------------------------- warnings
def test_self_intersection_rule():
    from osmag_llm.map.checks import self_intersects
    assert self_intersects([(0, 0), (4, 3), (4, 0), (0, 2)])                  # bow tie
    assert not self_intersects([(0, 0), (4, 0), (4, 3), (0, 3)])              # square
    assert not self_intersects([(0, 0), (4, 0), (4, 1), (4, 2), (4, 4), (0, 4)])  # collinear door nodes
    assert not self_intersects([(0, 0), (2, 0), (2, 2), (1, 1), (0, 2)])      # concave
    star = [(0, 0), (10, 0), (1, 5), (5, -3), (9, 5)]                         # pentagram: crossings everywhere
    assert self_intersects(star)


def test_geometry_warnings_and_validate_exit(tmp_path):
    # before: a bow tie, a zero-area sliver and an island room loaded with 0 warnings (osmag validate exit 0)
    p = os.path.join(REPO, "test", "data", "maps", "geometry_warnings.osm")
    m = load_map(p)
    got = [(w.code, w.element) for w in m.warnings]
    assert got == [("self_intersecting", "way -803 'bowtie'"), ("zero_area", "way -804 'sliver'"),
                   ("room_disconnected", "way -805 'island'")]
    r = subprocess.run([sys.executable, OSMAG, "validate", p], stdout=subprocess.PIPE, timeout=60)
    assert r.returncode == 1 and b"[room_disconnected]" in r.stdout and b"3 warnings" in r.stdout


def test_xml_errors_are_one_line(tmp_path):
    # found by bench/probe_hostile.py: libxml2's "Input is not proper UTF-8" message holds a line break, so the
    # CLI printed two lines
    p = tmp_path / "bad_utf8.osm"
    p.write_bytes(b"<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6'>\n  <node id='1' lat='1' lon='\x96'/>"
                  b"\n</osm>\n")
    r = subprocess.run([sys.executable, OSMAG, "info", str(p)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=30)
    err = r.stderr.decode()
    assert r.returncode == 1 and err.count("\n") == 1 and "not well-formed XML" in err, err
