"""C++ and Python map models agree (issue #3): the C++ `osmag_dump` against `osmag_llm.map` on every shared real map,
the demo map, the test vectors and the fuzz regression files.

Compared: every area polygon and node / passage / semantic node position to 1 mm; every resolved or inferred
reference (parent / from / to / room and how), stable ids, levels, the passage graph edges, the reference stats, the
warnings (code, element, line, message) and, for maps that fail, the error (message, line, element).
The binary is found in $OSMAG_LLM_BIN_DIR, .ws/catkin/devel/lib/osmag_llm or $CMAKE_PREFIX_PATH/lib/osmag_llm; the
tests skip when it is not built.
"""
import glob
import json
import os
import random
import subprocess

import pytest

from conftest import DATA, DEMO_MAP, REPO, SHARED_MAPS
from osmag_llm.map import MapError, load_map
from osmag_llm.map.canonical import dump_model

MM = 1e-3
BIN_NAME = "osmag_dump"


def _find_dump():
    dirs = []
    if os.environ.get("OSMAG_LLM_BIN_DIR"):
        dirs.append(os.environ["OSMAG_LLM_BIN_DIR"])
    dirs.append(os.path.join(REPO, ".ws", "catkin", "devel", "lib", "osmag_llm"))
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            dirs.append(os.path.join(prefix, "lib", "osmag_llm"))
    for d in dirs:
        p = os.path.join(d, BIN_NAME)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    return None


DUMP = _find_dump()
needs_cpp = pytest.mark.skipif(DUMP is None, reason="the C++ osmag_dump is not built (make build): looked in "
                               "$OSMAG_LLM_BIN_DIR, .ws/catkin/devel/lib/osmag_llm, $CMAKE_PREFIX_PATH/lib/osmag_llm")


def _maps():
    out = []
    if os.path.isdir(SHARED_MAPS):
        out += sorted(glob.glob(os.path.join(SHARED_MAPS, "*.osm")))
    if os.path.isfile(DEMO_MAP):
        out.append(DEMO_MAP)
    out += sorted(glob.glob(os.path.join(DATA, "maps", "*.osm")))
    return out


def _ids(paths):
    return [os.path.relpath(p, os.path.dirname(REPO)) for p in paths]


MAPS = _maps()
ERROR_FILES = sorted(glob.glob(os.path.join(DATA, "errors", "*.osm")))
FUZZ_FILES = sorted(glob.glob(os.path.join(DATA, "fuzz_regressions", "*.osm")))


def _run_cpp(path, *args):
    r = subprocess.run([DUMP] + list(args) + [path], stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
    return r.returncode, r.stdout.decode("utf-8"), r.stderr.decode("utf-8", "replace")


def _cpp_model(path):
    rc, out, err = _run_cpp(path)
    assert rc == 0, "osmag_dump failed on %s: %s" % (path, err)
    return json.loads(out)


def _cpp_warnings(path):
    rc, out, err = _run_cpp(path, "--warnings")
    assert rc == 0, err
    return json.loads(out)


def _close(a, b, what):
    assert abs(a - b) <= MM, "%s: %r vs %r" % (what, a, b)


def _xy(a, b, what):
    assert len(a) == 2 and len(b) == 2, what
    _close(a[0], b[0], what + " x")
    _close(a[1], b[1], what + " y")


def assert_models_agree(py, cc):
    assert cc["origin"] == py["origin"]
    assert cc["levels"] == py["levels"]
    assert sorted(cc["nodes"]) == sorted(py["nodes"])
    for nid, xy in py["nodes"].items():
        _xy(cc["nodes"][nid], xy, "node %s" % nid)

    assert [a["id"] for a in cc["areas"]] == [a["id"] for a in py["areas"]]
    for pa, ca in zip(py["areas"], cc["areas"]):
        for key in ("sid", "name", "levels", "area_type", "usage", "height", "parent", "parent_how"):
            assert ca[key] == pa[key], "area %s %s: C++ %r, Python %r" % (pa["id"], key, ca[key], pa[key])
        assert len(ca["polygon"]) == len(pa["polygon"]), "area %s polygon" % pa["id"]
        for k, (cp, pp) in enumerate(zip(ca["polygon"], pa["polygon"])):
            _xy(cp, pp, "area %s vertex %d" % (pa["id"], k))

    assert [p["id"] for p in cc["passages"]] == [p["id"] for p in py["passages"]]
    for pp, cp in zip(py["passages"], cc["passages"]):
        for key in ("name", "levels", "passage_type", "from", "to", "from_how", "to_how"):
            assert cp[key] == pp[key], "passage %s %s: C++ %r, Python %r" % (pp["id"], key, cp[key], pp[key])
        _xy(cp["a"], pp["a"], "passage %s a" % pp["id"])
        _xy(cp["b"], pp["b"], "passage %s b" % pp["id"])

    assert [s["sid"] for s in cc["semantic_nodes"]] == [s["sid"] for s in py["semantic_nodes"]]
    for ps, cs in zip(py["semantic_nodes"], cc["semantic_nodes"]):
        for key in ("id", "kind", "label", "observed", "level", "room", "room_how"):
            assert cs[key] == ps[key], "semantic %s %s: C++ %r, Python %r" % (ps["sid"], key, cs[key], ps[key])
        _xy([cs["x"], cs["y"]], [ps["x"], ps["y"]], "semantic %s" % ps["sid"])

    assert cc["graph_edges"] == py["graph_edges"]
    assert cc["ref_stats"] == py["ref_stats"]
    assert cc["warning_codes"] == py["warning_codes"]
    assert sorted(cc) == sorted(py)


def _py_warnings(m):
    return [{"code": w.code, "element": w.element, "line": w.line, "message": w.message} for w in m.warnings]


def _py_outcome(path):
    try:
        m = load_map(path)
    except MapError as e:
        return None, e
    return m, None


def _cpp_error(path):
    rc, out, err = _run_cpp(path)
    if rc == 0:
        return None
    assert rc == 1, "osmag_dump crashed or misbehaved on %s (exit %d): %s" % (path, rc, err)
    assert err.startswith("osmag_dump: error: ") and err.endswith("\n") and err.count("\n") == 1, err
    return err[len("osmag_dump: error: "):-1]  # one line (line breaks in quoted values are written \\n)


def assert_errors_agree(path, py_err, cc_text):
    assert cc_text is not None, "Python refuses %s (%s) but C++ loads it" % (path, py_err)
    if py_err.message.startswith("not well-formed XML"):
        # libxml2 and the C++ tokenizer (xml_prescan.cpp) word syntax errors differently: the kind and the file agree
        assert cc_text.startswith(path) and "not well-formed XML" in cc_text, (cc_text, str(py_err))
    else:
        assert cc_text == str(py_err)


# ---------------------------------------------------------------------------------------------------- tests
def test_there_are_maps_to_compare():
    assert len(MAPS) >= 5


@needs_cpp
@pytest.mark.parametrize("path", MAPS, ids=_ids(MAPS))
def test_cpp_and_python_models_agree(path):
    m = load_map(path)
    assert_models_agree(dump_model(m), _cpp_model(path))


@needs_cpp
@pytest.mark.parametrize("path", MAPS, ids=_ids(MAPS))
def test_cpp_and_python_warnings_agree(path):
    m = load_map(path)
    assert _cpp_warnings(path) == _py_warnings(m)


@needs_cpp
@pytest.mark.parametrize("path", ERROR_FILES, ids=_ids(ERROR_FILES))
def test_cpp_and_python_errors_agree(path):
    _, py_err = _py_outcome(path)
    assert py_err is not None
    assert_errors_agree(path, py_err, _cpp_error(path))


@needs_cpp
@pytest.mark.parametrize("path", FUZZ_FILES, ids=_ids(FUZZ_FILES))
def test_fuzz_regressions_agree(path):
    m, py_err = _py_outcome(path)
    if py_err is not None:
        assert_errors_agree(path, py_err, _cpp_error(path))
    else:
        assert_models_agree(dump_model(m), _cpp_model(path))
        assert _cpp_warnings(path) == _py_warnings(m)


@needs_cpp
@pytest.mark.parametrize("path", MAPS + FUZZ_FILES, ids=_ids(MAPS + FUZZ_FILES))
def test_the_two_dumps_are_the_same_text(path):
    """Beyond the 1 mm comparison above: `osmag dump` and `osmag_dump` print the same bytes (the sign of a zero
    coordinate too: fuzz_regressions/minus_zero.osm)."""
    m, py_err = _py_outcome(path)
    if py_err is not None:
        return
    rc, out, err = _run_cpp(path)
    assert rc == 0, err
    assert json.dumps(dump_model(m), indent=1, sort_keys=True) + "\n" == out


def _mutants(data, rng, n):
    """Small deterministic mutations of a valid map: attribute values swapped, lines dropped or duplicated, tags
    renamed, numbers perturbed; the kinds of untidiness a hand-edited map has."""
    lines = data.split(b"\n")
    values = [b"0", b"1", b"-1", b"1;2", b"", b"nan", b"x", b"area", b"passage", b"structure", b"room", b"root"]
    for _ in range(n):
        ls = list(lines)
        for _k in range(rng.randint(1, 4)):
            i = rng.randrange(len(ls))
            op = rng.randrange(6)
            if op == 0 and len(ls) > 3:
                del ls[i]
            elif op == 1:
                ls.insert(i, ls[rng.randrange(len(ls))])
            elif op == 2 and (b"v='" in ls[i] or b'v="' in ls[i]):
                q = b"'" if b"v='" in ls[i] else b'"'
                head, _, rest = ls[i].partition(b"v=" + q)
                _, _, tail = rest.partition(q)
                ls[i] = head + b"v=" + q + rng.choice(values) + q + tail
            elif op == 3:
                ls[i] = ls[i].replace(b"osmAG:parent", b"osmAG:parant").replace(b"level", b"levels")
            elif op == 4:
                ls[i] = ls[i].replace(b"'-", b"'-1", 1)
            else:
                j = rng.randrange(len(ls))
                ls[i], ls[j] = ls[j], ls[i]
        yield b"\n".join(ls)


@needs_cpp
def test_mutated_vectors_agree(tmp_path):
    """Differential check on 40 mutants of each test vector: both refuse (same error) or both load (same model)."""
    rng = random.Random(20240603)
    sources = sorted(glob.glob(os.path.join(DATA, "maps", "*.osm")))
    loaded = refused = 0
    k = 0
    for src in sources:
        with open(src, "rb") as f:
            data = f.read()
        for mut in _mutants(data, rng, 40):
            p = str(tmp_path / ("mutant_%03d.osm" % k))
            k += 1
            with open(p, "wb") as f:
                f.write(mut)
            m, py_err = _py_outcome(p)
            if py_err is not None:
                refused += 1
                assert_errors_agree(p, py_err, _cpp_error(p))
            else:
                loaded += 1
                assert_models_agree(dump_model(m), _cpp_model(p))
                assert _cpp_warnings(p) == _py_warnings(m), p
    print("mutants: %d loaded, %d refused" % (loaded, refused))
    assert loaded > 20 and refused > 5, (loaded, refused)
