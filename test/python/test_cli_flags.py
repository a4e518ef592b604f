"""Numeric flags of the map CLIs (issue #13): NaN, inf, negative and absurd values are one-line errors.

Before (3ba84ba): `--max-mb inf` / `1e30` raised OverflowError (Python) and wrapped to 0 in osmag_dump; `-1` was
taken; osmag render took `--wall-thickness -5`, `--padding nan` and `--max-cells -1` (read as 2^64 - 1)."""
import os
import subprocess
import sys

import pytest

from conftest import DEMO_MAP, REPO
from test_map_agreement import DUMP, needs_cpp

OSMAG = os.path.join(REPO, "scripts", "osmag")
RENDER = os.path.join(os.path.dirname(DUMP), "osmag_render") if DUMP else None


def _run(argv):
    r = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60)
    return r.returncode, r.stdout.decode(), r.stderr.decode()


def _one_line_error(rc, err, *words):
    assert rc == 2, (rc, err)
    last = err.strip().splitlines()[-1]
    assert "error:" in last and all(w in last for w in words), err
    assert "Traceback" not in err


@pytest.mark.parametrize("cmd", ["info", "strip"])
@pytest.mark.parametrize("value", ["inf", "1e30", "-1", "nan"])
def test_python_max_mb(cmd, value):
    rc, _, err = _run([sys.executable, OSMAG, cmd, DEMO_MAP, "--max-mb", value])
    _one_line_error(rc, err, "--max-mb", value)


@pytest.mark.parametrize("cmd", ["retrieve", "rooms", "eval", "enrich"])
def test_other_subcommands_max_mb(cmd):
    extra = {"retrieve": ["cup"], "rooms": [], "eval": ["queries.json"], "enrich": ["--instances", "x.json"]}[cmd]
    rc, _, err = _run([sys.executable, OSMAG, cmd, DEMO_MAP] + extra + ["--max-mb", "inf"])
    _one_line_error(rc, err, "--max-mb", "inf")


def test_python_align_pairs_must_be_finite():
    rc, _, err = _run([sys.executable, OSMAG, "align", "--pair", "0", "0", "nan", "0", "--pair", "1", "1", "1", "1"])
    _one_line_error(rc, err, "--pair", "nan")


@needs_cpp
@pytest.mark.parametrize("value", ["inf", "1e30", "-1", "nan", "x", "0x10"])   # 0x10: strtod's hexadecimal
def test_cpp_dump_max_mb(value):
    rc, _, err = _run([DUMP, "--max-mb", value, DEMO_MAP])
    assert rc == 2 and err == "osmag_dump: error: --max-mb must be a number in (0, 1e6] MB, got '%s'\n" % value


@needs_cpp
@pytest.mark.parametrize("flag,value", [("--wall-thickness", "-5"), ("--padding", "nan"), ("--max-cells", "-1"),
                                        ("--max-cells", "1e30"), ("--max-cells", "2.5"), ("--resolution", "inf"),
                                        ("--resolution", "0"), ("--passage-margin", "-0.1"),
                                        ("--max-passage-depth", "1e9")])
def test_cpp_render_flags(flag, value):
    for argv in ([RENDER], [sys.executable, OSMAG, "render"]):   # the binary and `osmag render` (dispatched)
        rc, _, err = _run(argv + [DEMO_MAP, "--level", "1", "--no-write", flag, value])
        assert rc == 2 and err.count("\n") == 1, err
        assert err.startswith("osmag render: error: %s must be" % flag) and "'%s'" % value in err, err


@needs_cpp
def test_cpp_render_reads_decimals_only():
    """strtod also reads hexadecimal ('0x1' = 1): refused, as the Python tools and osmag_dump refuse it."""
    rc, _, err = _run([RENDER, DEMO_MAP, "--level", "1", "--no-write", "--resolution", "0x1"])
    assert rc == 2 and err == "osmag render: error: --resolution needs a number, got '0x1'\n", err


@needs_cpp
def test_cpp_render_accepts_good_flags():
    rc, out, err = _run([RENDER, DEMO_MAP, "--level", "1", "--no-write", "--wall-thickness", "0", "--padding", "0",
                         "--max-cells", "4000000"])
    assert rc == 0, err
    assert "level 1:" in out
