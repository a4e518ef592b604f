"""Every hard-error case: a MapError naming file, line and element; CLIs print one line and exit non-zero."""
import json
import os
import subprocess
import sys

import pytest

from conftest import DATA, REPO
from osmag_llm.map import MapError, load_map, load_map_bytes

with open(os.path.join(DATA, "errors", "errors.json")) as _f:
    CASES = json.load(_f)["cases"]


@pytest.mark.parametrize("name", sorted(CASES))
def test_error_names_the_culprit(name):
    path = os.path.join(DATA, "errors", name)
    want = CASES[name]
    with pytest.raises(MapError) as ei:
        load_map(path)
    err = ei.value
    for part in want["contains"]:
        assert part in str(err), (name, str(err))
    assert err.path == path
    assert path in str(err)
    if want["line"] is not None:
        assert err.line == want["line"], (name, err.line)
    assert err.element == want["element"], (name, err.element)


def test_every_error_file_is_listed():
    files = sorted(f for f in os.listdir(os.path.join(DATA, "errors")) if f.endswith(".osm"))
    assert files == sorted(CASES)


def test_size_limit(tmp_path):
    p = tmp_path / "big.osm"
    p.write_bytes(b"<osm>" + b" " * 5000 + b"</osm>")
    with pytest.raises(MapError) as ei:
        load_map(str(p), max_bytes=1000)
    assert "over the limit of 1000 bytes" in str(ei.value) and str(p) in str(ei.value)


def test_missing_file_is_a_map_error(tmp_path):
    with pytest.raises(MapError) as ei:
        load_map(str(tmp_path / "nope.osm"))
    assert "cannot read file" in str(ei.value)


def test_entities_are_never_expanded_even_without_doctype_check():
    # An entity reference with no declaration is not well-formed XML: refused, never resolved.
    data = b"<osm><node id='-1' lat='1' lon='1'><tag k='name' v='&xxe;'/></node></osm>"
    with pytest.raises(MapError):
        load_map_bytes(data)


@pytest.mark.parametrize("name", ["not_xml.osm", "missing_node.osm", "billion_laughs.osm"])
def test_cli_one_clear_line_no_traceback(name):
    path = os.path.join(DATA, "errors", name)
    r = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "osmag"), "info", path],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=60)
    assert r.returncode == 1
    assert "Traceback" not in r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and path in lines[0] and "error" in lines[0]
