"""``osmag retrieve``: works without a ROS master, JSON output, clear one-line errors, warm answer < 1 s."""
import json
import os
import subprocess
import sys
import time

import pytest

from osmag_llm.retrieval.embedder import check_model_dir, default_model_dir, runtime_missing, ModelDirError

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEMO = os.path.join(REPO, "maps", "demo_building.osm")


def run(*args, env_extra=None):
    env = dict(os.environ)
    env.pop("ROS_MASTER_URI", None)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:1"    # no master: must not matter
    env["PYTHONPATH"] = os.path.join(REPO, "src") + os.pathsep + env.get("PYTHONPATH", "")
    env["OPENBLAS_NUM_THREADS"] = "1"
    env.update(env_extra or {})
    p = subprocess.run([sys.executable, "-m", "osmag_llm.cli.main", "retrieve"] + list(args), env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture
def model_dir():
    miss = runtime_missing()
    if miss:
        pytest.skip("offline retriever needs the Python package '%s'" % miss)
    try:
        check_model_dir(default_model_dir())
    except ModelDirError as e:
        pytest.skip("offline model dir absent: %s" % e)
    return default_model_dir()


def test_offline_answer_json_and_warm_time(tmp_path, model_dir):
    cache = str(tmp_path / "cache")
    rc, out, err = run(DEMO, "where is the coffee machine?", "--json", "--cache-dir", cache)
    assert rc == 0, err
    d = json.loads(out)
    assert d["outcome_name"] == "SUCCESS" and d["backend"] == "offline"
    assert d["nodes"][0]["room_name"] == "kitchen" and d["nodes"][0]["label"] == "coffee machine"
    t0 = time.monotonic()
    rc, out, err = run(DEMO, "where is the coffee machine?", "--cache-dir", cache)
    wall = time.monotonic() - t0
    assert rc == 0 and "cached" in out and "kitchen" in out
    print("\n[osmag retrieve] warm (response cache) wall time: %.2f s" % wall)
    assert wall < 2.0          # target < 1 s (measured ~0.1-0.2 s); slack for a loaded CI machine
    rc, out, err = run(DEMO, "sofa", "--cache-dir", cache, "--no-cache")
    assert rc == 0 and "lounge" in out and "cached" not in out


def test_errors_are_one_line(tmp_path):
    rc, out, err = run(str(tmp_path / "missing.osm"), "sofa")
    assert rc == 1 and "missing.osm" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    rc, out, err = run(DEMO, "   ", "--cache-dir", "none")
    assert rc == 1 and "BAD_QUERY" in err and "empty" in err and "Traceback" not in err
    rc, out, err = run(DEMO, "sofa", "--model-dir", str(tmp_path / "nomodel"), "--cache-dir", "none")
    assert rc == 1 and "BACKEND_ERROR" in err and "nomodel" in err and "Traceback" not in err
    bad = tmp_path / "bad.yaml"
    bad.write_text("backend: gpt\n")
    rc, out, err = run(DEMO, "sofa", "--config", str(bad))
    assert rc == 1 and "backend" in err and "Traceback" not in err
    rc, out, err = run(DEMO, "sofa", "--prompt-dir", str(tmp_path))
    assert rc == 1 and "retrieval_system.txt" in err and "Traceback" not in err


def test_openai_backend_via_cli(tmp_path):
    pytest.importorskip("openai")
    from osmag_llm.testing.fake_openai import FakeOpenAIServer
    from osmag_llm.map import load_map
    from osmag_llm.retrieval.mapindex import MapIndex
    ix = MapIndex(load_map(DEMO))
    lounge = [a for a in ix.rooms if a.name == "lounge"][0]
    body = json.dumps({"reasoning": "sofas are in lounges",
                       "rooms": [{"room_id": lounge.sid, "nodes": [ix.nodes_in(lounge)[0].sid]}]})
    with FakeOpenAIServer([{"content": body}]) as srv:
        rc, out, err = run(DEMO, "sofa", "--backend", "openai", "--base-url", srv.base_url, "--model", "m",
                           "--api-key-env", "NO_SUCH_KEY_VAR", "--json", "--cache-dir", "none", "--mode", "one_stage")
        assert rc == 0, err
        d = json.loads(out)
        assert d["backend"] == "openai:m" and d["nodes"][0]["room_name"] == "lounge"
        assert d["reasoning"] == "sofas are in lounges"
