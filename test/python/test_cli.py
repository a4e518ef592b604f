"""The osmag CLI: info, validate, strip, dump, align, native dispatch."""
import json
import os
import subprocess
import sys

from conftest import DATA, REPO

OSMAG = [sys.executable, os.path.join(REPO, "scripts", "osmag")]


def run(*args):
    r = subprocess.run(OSMAG + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=120)
    return r.returncode, r.stdout, r.stderr


def test_info_counts():
    rc, out, err = run("info", os.path.join(DATA, "maps", "multilevel.osm"))
    assert rc == 0, err
    assert "levels: 4 (-1, 0.5, 1, 2)" in out
    assert "areas: 10" in out and "passage graph: 4 edges" in out
    assert "references: 0 by id, 15 by name, 0 inferred, 0 unresolved" in out


def test_info_shared_shanghaitech(shared_maps_dir):
    rc, out, _ = run("info", os.path.join(shared_maps_dir, "shanghaitech_d2_1_2F_3F.osm"))
    assert rc == 0
    assert "levels: 3 (1, 2, 3)" in out and "areas: 73" in out and "passages: 97" in out
    assert "inferred" in out


def test_validate_exit_codes():
    assert run("validate", os.path.join(DATA, "maps", "two_rooms.osm"))[0] == 0
    rc, out, _ = run("validate", os.path.join(DATA, "maps", "untidy.osm"))
    assert rc == 1 and "unclosed_ring" in out and "6 warnings" in out
    rc, out, _ = run("validate", os.path.join(DATA, "errors", "bad_lat.osm"))
    assert rc == 1 and "error:" in out and "node -2" in out


def test_strip_has_no_coordinates():
    rc, out, _ = run("strip", os.path.join(DATA, "maps", "semantic.osm"))
    assert rc == 0
    assert "kitchen" in out and "measuring cup" in out and "fridge" in out
    assert "31.0" not in out and "121.0" not in out and "lat" not in out


def test_dump_is_json():
    rc, out, _ = run("dump", os.path.join(DATA, "maps", "two_rooms.osm"))
    d = json.loads(out)
    assert rc == 0 and len(d["areas"]) == 3 and d["graph_edges"] == [["-101", "-102", "-103"]]


def test_align_cli(tmp_path):
    p = tmp_path / "pairs.txt"
    p.write_text("# map_x map_y osmag_x osmag_y\n0 0 10 5\n1 0 10 6\n0 2 8 5\n")
    rc, out, _ = run("align", "--pairs", str(p))
    assert rc == 0 and "yaw 1.570796" in out and "rms residual 0.000" in out
    p.write_text("0 0 10\n")
    rc, _, err = run("align", "--pairs", str(p))
    assert rc == 1 and "expected 4 numbers" in err and "Traceback" not in err


def test_native_subcommand_message_when_not_built():
    env = dict(os.environ, OSMAG_LLM_BIN_DIR="/nonexistent", CMAKE_PREFIX_PATH="")
    r = subprocess.run(OSMAG + ["render", "--help"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, env=env, cwd="/", timeout=60)
    from osmag_llm.cli.native import find_binary
    if find_binary("osmag_render"):   # built in this checkout's workspace: it must run instead
        assert "not built" not in r.stderr
    else:
        assert r.returncode == 2 and "osmag_render" in r.stderr and "not built" in r.stderr


def test_map_commands_run_without_the_cyclic_gc(capsys):
    """`osmag info/validate/strip/dump` load one map and exit: the collector is off for them (each collection
    re-walked a 50,000-room model for 0.5 s); other subcommands keep it."""
    import gc
    from osmag_llm.cli.main import main
    demo = os.path.join(REPO, "maps", "demo_building.osm")
    try:
        for argv in (["info", demo], ["strip", demo], ["dump", demo], ["validate", demo]):
            gc.enable()
            main(argv)
            assert not gc.isenabled(), argv
        gc.enable()
        main(["align", "--pair", "0", "0", "1", "1", "--pair", "1", "0", "2", "1"])
        assert gc.isenabled()
    finally:
        gc.enable()
    capsys.readouterr()


FAST_EXIT = ("import atexit, sys\n"
             "atexit.register(lambda: sys.stderr.write('teardown\\n'))\n"
             "from osmag_llm.cli.main import main\n"
             "sys.exit(main(sys.argv[1:], fast_exit=True))\n")


def _fast_exit(argv, stdout=subprocess.PIPE):
    env = dict(os.environ, PYTHONPATH=os.path.join(REPO, "src"))
    return subprocess.run([sys.executable, "-c", FAST_EXIT] + argv, stdout=stdout, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=120, env=env)


def test_map_commands_exit_without_teardown_and_lose_no_output(capsys):
    """The osmag script ends a map command with os._exit after flushing (no teardown of a large model): the output
    is the whole output, the exit code the command's; other commands end normally."""
    import gc
    from osmag_llm.cli.main import main
    big = os.path.join(REPO, "maps", "demo_building.osm")
    try:
        main(["dump", big])                           # in process: returns (and turns the gc off, as the CLI does)
    finally:
        gc.enable()
    whole = capsys.readouterr().out
    assert len(whole) > 65536                         # more than a pipe holds: written while the reader reads
    r = _fast_exit(["dump", big])
    assert r.returncode == 0 and r.stdout == whole and "teardown" not in r.stderr
    r = _fast_exit(["validate", os.path.join(DATA, "maps", "untidy.osm")])
    assert r.returncode == 1 and "6 warnings" in r.stdout and "teardown" not in r.stderr
    r = _fast_exit(["align", "--pair", "0", "0", "1", "1", "--pair", "1", "0", "2", "1"])
    assert r.returncode == 0 and "teardown" in r.stderr
    with open("/dev/full", "w") as full:              # output that cannot be written: an error, not exit 0
        r = _fast_exit(["info", big], stdout=full)
    assert r.returncode == 1 and "No space left" in r.stderr and "teardown" not in r.stderr


def test_fast_exit_reports_output_it_could_not_flush():
    """Output still buffered at the fast exit that cannot be written (a full disk) gives exit 1 and one error line;
    a reader that closed the pipe (`osmag strip MAP | head`) does not."""
    code = ("import io, sys\n"
            "class Out(io.StringIO):\n"
            "    def flush(self):\n"
            "        raise %s\n"
            "sys.stdout = Out()\n"
            "from osmag_llm.cli.main import _exit_now\n"
            "_exit_now(0)\n")
    env = dict(os.environ, PYTHONPATH=os.path.join(REPO, "src"))
    for exc, rc in (("OSError(28, 'No space left on device')", 1), ("BrokenPipeError(32, 'Broken pipe')", 0)):
        r = subprocess.run([sys.executable, "-c", code % exc], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, timeout=60, env=env)
        assert r.returncode == rc, (exc, r.stderr)
        assert r.stderr == ("osmag: error: writing the output: [Errno 28] No space left on device\n" if rc else "")
