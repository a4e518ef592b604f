"""Atomic writes of the Python tools (issue #13): modes kept, temp files of killed writes cleaned.

Before (3ba84ba): a new file written by write_atomic (e.g. `osmag enrich --out NEW`) got mkstemp's mode 0600 instead
of the input's; temp files left by a kill were never removed."""
import os
import shutil
import subprocess
import sys

from osmag_llm.cli.main import main
from osmag_llm.map.xml_io import write_atomic

from conftest import DATA


def test_new_file_gets_the_umask_mode_or_the_inputs(tmp_path):
    old = os.umask(0o022)
    try:
        p = str(tmp_path / "plain.json")
        write_atomic(p, b"{}")
        assert os.stat(p).st_mode & 0o777 == 0o644
        src = tmp_path / "input.osm"
        src.write_bytes(b"<osm/>")
        os.chmod(str(src), 0o640)
        q = str(tmp_path / "out.osm")
        write_atomic(q, b"<osm/>", mode_from=str(src))
        assert os.stat(q).st_mode & 0o777 == 0o640
        os.chmod(q, 0o604)                      # a replaced file keeps its own mode
        write_atomic(q, b"<osm></osm>", mode_from=str(src))
        assert os.stat(q).st_mode & 0o777 == 0o604
    finally:
        os.umask(old)


def test_enrich_output_keeps_the_input_mode(tmp_path):
    for name in ("instances.json", "toaster.ply"):
        shutil.copy(os.path.join(DATA, "enrichment", name), str(tmp_path / name))
    src = tmp_path / "semantic.osm"
    shutil.copy(os.path.join(DATA, "maps", "semantic.osm"), str(src))
    os.chmod(str(src), 0o664)
    out = tmp_path / "enriched.osm"
    assert main(["enrich", str(src), "--instances", str(tmp_path / "instances.json"), "--transform",
                 "2,1,1.5707963267948966", "--out", str(out)]) == 0
    assert os.stat(str(out)).st_mode & 0o777 == 0o664


def test_temp_files_of_killed_writers_are_cleaned(tmp_path):
    target = str(tmp_path / "map.osm")
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()                                              # a pid that no longer runs
    stale = tmp_path / (".map.osm.osmag-tmp.%d.abc.tmp" % dead.pid)
    stale.write_bytes(b"half a map")
    alive = tmp_path / (".map.osm.osmag-tmp.%d.def.tmp" % os.getppid())   # a running writer's: kept
    alive.write_bytes(b"in progress")
    other = tmp_path / ".other.osm.osmag-tmp.1.x.tmp"                    # another file's: not ours to judge
    other.write_bytes(b"x")
    write_atomic(target, b"<osm/>")
    assert not stale.exists() and alive.exists() and other.exists()
    assert sorted(os.listdir(str(tmp_path))) == sorted([alive.name, other.name, "map.osm"])
