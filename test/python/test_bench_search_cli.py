"""bench/bench_search.py's command line: bad input is refused before the run with one line (exit 2), never a
traceback, and --json never overwrites a benchmark's own files (it did: queries.json held the episodes after)."""
import json
import os
import subprocess
import sys

import pytest

from conftest import REPO

SCRIPT = os.path.join(REPO, "bench", "bench_search.py")


@pytest.fixture
def bench_dir(tmp_path):
    d = tmp_path / "b1"
    d.mkdir()
    (d / "queries.json").write_text(json.dumps([{"query": "find the kettle", "kind": "static"}]))
    (d / "world.yaml").write_text("robot: {x: 0, y: 0}\n")
    return d


def _run(*args):
    return subprocess.run([sys.executable, SCRIPT] + [str(a) for a in args], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, timeout=120)


@pytest.mark.parametrize("extra, said", [
    (["--json", "{d}/queries.json"], "is the benchmark's queries.json (an input); refusing to overwrite it"),
    (["--json", "{d}"], "is a directory"),
    (["--json", "/proc/no/such/out.json"], "no directory /proc/no/such"),
    (["--range", "nan"], "--range: must be a finite number > 0"),
    (["--range", "-1"], "--range: must be a finite number > 0"),
    (["--kinds", "nosuchkind"], "invalid choice: 'nosuchkind'"),
    (["--set", "nosuch=1"], "unknown executive parameter 'nosuch'"),
    (["--set", "max_rounds=nan"], "executive parameter max_rounds: 'nan' is not a int"),
    (["--set", "max_rounds"], "--set max_rounds: expected KEY=VALUE"),
])
def test_bad_input_is_one_line_and_nothing_is_overwritten(bench_dir, extra, said):
    before = (bench_dir / "queries.json").read_bytes()
    r = _run(bench_dir, *[x.format(d=bench_dir) for x in extra])
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert said in r.stderr and "Traceback" not in r.stderr and r.stdout == ""
    assert (bench_dir / "queries.json").read_bytes() == before


def test_a_directory_that_is_no_benchmark(tmp_path):
    r = _run(tmp_path)
    assert r.returncode == 2 and "not a benchmark directory of osmag benchmark make (no queries.json, world.yaml)" \
        in r.stderr and "Traceback" not in r.stderr
