"""Retrieval against a real local LLM server (llama.cpp via xllamacpp, gemma-3-270m Q4_K_M on the CPU).

Run by ``make test-llm`` (tools/test_llm.sh starts the server and sets OSMAG_LLM_BASE_URL); never by ``make test``.
Asserts the protocol, not the model's wisdom: every answer schema-valid (no fallback), 0 invalid ids in the raw
outputs over >= 20 queries, usage fields present, ``osmag eval`` on the demo map and on a generated benchmark of a real
building (two-stage), and the timeout reservation against the real server.  Timings, tokens and the first-room rate are written to $OSMAG_LLM_REPORT and printed.
"""
import json
import os
import subprocess
import sys
import time

import pytest

from osmag_llm.retrieval import RetrievalConfig, Retriever
from osmag_llm.retrieval.result import SUCCESS

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEMO = os.path.join(REPO, "maps", "demo_building.osm")
DEMO_Q = os.path.join(REPO, "maps", "demo_building_queries.json")
URL = os.environ.get("OSMAG_LLM_BASE_URL", "")
N = int(os.environ.get("OSMAG_LLM_QUERIES", "20"))
BENCH_N = int(os.environ.get("OSMAG_LLM_BENCH_QUERIES", "8"))
SHANGHAITECH = os.path.join(REPO, "..", "shared", "maps", "shanghaitech_d2_1_2F_3F.osm")
OSMAG = [sys.executable, os.path.join(REPO, "scripts", "osmag")]
REPORT = {}

pytestmark = pytest.mark.skipif(not URL, reason="OSMAG_LLM_BASE_URL not set: run make test-llm")


def settings(**kw):
    d = dict(backend="openai", mode="one_stage", max_rooms=1, max_nodes_per_room=1, max_output_tokens=120,
             response_cache=False, request_timeout_s=300.0, fallback_reserve_s=5.0,
             chat=dict(base_url=URL, model="gemma-3-270m", api_key_env="OSMAG_LLM_NO_KEY", timeout_s=290.0,
                       max_retries=0, temperature=0.0,
                       # the 270M base model otherwise fills the grammar's optional whitespace up to max_tokens
                       extra_body={"frequency_penalty": 1.5, "repeat_last_n": 32}))
    d.update(kw)
    return d


def pick(queries, n):
    """n queries, round-robin over the kinds (static, constrained, viewpoint-only, unmapped)."""
    kinds = {}
    for q in queries:
        kinds.setdefault(q["kind"], []).append(q)
    out = []
    while len(out) < n and any(kinds.values()):
        for k in sorted(kinds):
            if kinds[k] and len(out) < n:
                out.append(kinds[k].pop(0))
    return out


@pytest.fixture(scope="module")
def rt():
    return Retriever(DEMO, RetrievalConfig.from_dict(settings()))


def _write_report():
    path = os.environ.get("OSMAG_LLM_REPORT")
    if path:
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(REPORT, f, indent=1)
        os.replace(tmp, path)


def test_queries_schema_valid_zero_invalid_ids(rt):
    queries = pick(json.load(open(DEMO_Q, encoding="utf-8")), N)
    assert len(queries) >= min(N, 20)
    rows = []
    t0 = time.monotonic()
    for q in queries:
        res = rt.retrieve(q["query"])
        first = res.room_names()[0] if res.nodes else ""
        rows.append({"query": q["query"], "kind": q["kind"], "outcome": res.outcome_name,
                     "fallback": res.fallback_used, "invalid_ids": res.invalid_ids, "first_room": first,
                     "right_room_first": first in q["rooms"], "tokens_in": res.tokens_in,
                     "tokens_out": res.tokens_out, "latency_s": round(res.latency_s, 2), "message": res.message})
        print("  %-45s %-8s %-20s inv=%d in=%d out=%d %.1f s%s" % (q["query"][:45], q["kind"], first[:20],
              res.invalid_ids, res.tokens_in, res.tokens_out, res.latency_s, " FALLBACK" if res.fallback_used
              else ""))
    lat = sorted(r["latency_s"] for r in rows)
    REPORT["demo_one_stage"] = {
        "queries": len(rows), "schema_valid": sum(1 for r in rows if r["outcome"] == "SUCCESS" and not r["fallback"]),
        "invalid_ids": sum(r["invalid_ids"] for r in rows),
        "right_room_first": sum(1 for r in rows if r["right_room_first"]),
        "tokens_in": sum(r["tokens_in"] for r in rows), "tokens_out": sum(r["tokens_out"] for r in rows),
        "latency_median_s": lat[len(lat) // 2], "latency_max_s": lat[-1],
        "wall_s": round(time.monotonic() - t0, 1), "rows": rows}
    _write_report()
    s = REPORT["demo_one_stage"]
    print("\n[real LLM] %d queries: %d schema-valid, %d invalid ids, right room first %d, tokens %d in / %d out, "
          "latency median %.1f s, max %.1f s" % (s["queries"], s["schema_valid"], s["invalid_ids"],
                                               s["right_room_first"], s["tokens_in"], s["tokens_out"],
                                               s["latency_median_s"], s["latency_max_s"]))
    bad = [r for r in rows if r["outcome"] != "SUCCESS" or r["fallback"]]
    assert not bad, bad
    assert s["invalid_ids"] == 0, [r for r in rows if r["invalid_ids"]]
    assert all(r["tokens_in"] > 0 and r["tokens_out"] > 0 for r in rows)   # the server's usage fields


def test_two_stage_and_context(rt):
    """Stage 1 constrained to room ids, stage 2 to the chosen rooms' nodes; exclusions are honoured."""
    ex = [n.node_id for n in rt.offline().retrieve("coffee machine").nodes[:1]]
    res = rt.retrieve("coffee machine", mode="two_stage", exclude=ex, robot_level="1")
    REPORT["two_stage"] = {"outcome": res.outcome_name, "fallback": res.fallback_used, "invalid_ids": res.invalid_ids,
                           "tokens_in": res.tokens_in, "tokens_out": res.tokens_out,
                           "latency_s": round(res.latency_s, 2), "rooms": res.room_names()}
    _write_report()
    assert res.outcome == SUCCESS and not res.fallback_used, res.message
    assert res.invalid_ids == 0 and not set(ex) & {n.node_id for n in res.nodes}


def test_osmag_eval_cli(tmp_path):
    qs = pick(json.load(open(DEMO_Q, encoding="utf-8")), 4)
    qf = tmp_path / "q.json"
    qf.write_text(json.dumps(qs))
    cfg = tmp_path / "llm.yaml"
    import yaml
    cfg.write_text(yaml.safe_dump(settings()))
    out = tmp_path / "eval.json"
    t0 = time.monotonic()
    p = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "osmag"), "eval", DEMO, str(qf), "--config",
                        str(cfg), "--json", str(out)], capture_output=True, text=True, timeout=1800)
    REPORT["osmag_eval"] = {"queries": len(qs), "rc": p.returncode, "wall_s": round(time.monotonic() - t0, 1),
                            "stdout": p.stdout[-2000:]}
    _write_report()
    print(p.stdout)
    assert p.returncode == 0, p.stderr[-2000:]
    assert out.exists() and json.loads(out.read_text())


@pytest.fixture(scope="module")
def bench_dir(tmp_path_factory):
    """A semantic benchmark generated from the real ShanghaiTech map (seed 11), else (no ../shared) from a synthetic
    40-room building: a map the prompt examples were not written for."""
    d = tmp_path_factory.mktemp("bench")
    src = SHANGHAITECH
    if not os.path.exists(src):
        src = str(d / "synthetic.osm")
        subprocess.run([sys.executable, os.path.join(REPO, "bench", "make_bench_map.py"), src, "--rooms", "40",
                        "--levels", "2", "--seed", "0"], check=True, capture_output=True)
    out = d / "b"
    subprocess.run(OSMAG + ["benchmark", "make", src, "--seed", "11", "--out", str(out), "-q"], check=True,
                   capture_output=True)
    return str(out)


def test_generated_benchmark_osmag_eval_two_stage(bench_dir, tmp_path):
    """osmag eval of a generated benchmark through the real server, two-stage (the one-stage prompt of a real
    building's semantic map does not fit the 8192-token context): stage 1 answers room ids, stage 2 that room's node
    ids, both constrained by the schema; every answer schema-valid without the fallback, 0 invalid ids."""
    queries = pick(json.load(open(os.path.join(bench_dir, "queries.json"), encoding="utf-8")), BENCH_N)
    qf = tmp_path / "q.json"
    qf.write_text(json.dumps(queries))
    cfg = tmp_path / "llm.yaml"
    import yaml
    cfg.write_text(yaml.safe_dump(settings(mode="two_stage")))
    out = tmp_path / "eval.json"
    t0 = time.monotonic()
    p = subprocess.run(OSMAG + ["eval", os.path.join(bench_dir, "map.osm"), str(qf), "--config", str(cfg), "--json",
                                str(out)], capture_output=True, text=True, timeout=3600)
    wall = time.monotonic() - t0
    assert p.returncode == 0, p.stderr[-2000:]
    rep = json.loads(out.read_text())
    rows = rep["queries"]
    for r in rows:
        print("  %-45s %-14s %-22s inv=%d in=%d out=%d %.1f s%s" % (
            r["query"][:45], r["kind"], (r["returned_rooms"] or [""])[0][:22], r["invalid_ids"], r["tokens_in"],
            r["tokens_out"], r["latency_s"], " FALLBACK" if r["fallback_used"] else ""))
    lat = sorted(r["latency_s"] for r in rows)
    a = rep["summary"]["all"]
    REPORT["benchmark_two_stage"] = {
        "map": os.path.basename(os.path.realpath(SHANGHAITECH)) if os.path.exists(SHANGHAITECH) else "synthetic 40",
        "seed": 11, "queries": len(rows), "errors": a["errors"], "fallbacks": a["fallbacks"],
        "invalid_ids": a["invalid_ids"], "first_room_count": a["first_room_count"],
        "by_kind": {k: v["first_room_count"] for k, v in rep["summary"].items() if k != "all"},
        "tokens_in": sum(r["tokens_in"] for r in rows), "tokens_out": sum(r["tokens_out"] for r in rows),
        "latency_median_s": round(lat[len(lat) // 2], 1), "latency_max_s": round(lat[-1], 1),
        "wall_s": round(wall, 1)}
    _write_report()
    s = REPORT["benchmark_two_stage"]
    print("\n[real LLM, generated benchmark] %s" % json.dumps(s))
    assert len(rows) == len(queries) >= min(BENCH_N, 8)
    assert a["errors"] == 0 and a["fallbacks"] == 0, [r for r in rows
                                                      if r["fallback_used"] or r["outcome"] != "SUCCESS"]
    assert a["invalid_ids"] == 0, [r for r in rows if r["invalid_ids"]]
    assert all(r["tokens_in"] > 0 and r["tokens_out"] > 0 for r in rows)   # the server's usage fields


def test_timeout_reserved_for_fallback():
    """A whole-request timeout far below what the model needs: the answer comes from the fallback in time."""
    r = Retriever(DEMO, RetrievalConfig.from_dict(settings(fallback_reserve_s=1.0)))
    r.offline()
    t0 = time.monotonic()
    res = r.retrieve("stapler", timeout_s=4.0)
    wall = time.monotonic() - t0
    REPORT["timeout"] = {"timeout_s": 4.0, "wall_s": round(wall, 2), "fallback": res.fallback_used,
                         "message": res.message}
    _write_report()
    assert res.outcome == SUCCESS and res.fallback_used and wall < 4.5, (wall, res.message)


def test_retrieval_service_node():
    """The retrieval_server node (ROS) with backend openai against the real server: one query through the
    service, within the request's timeout_s."""
    pytest.importorskip("rospy")
    srvmod = pytest.importorskip("osmag_llm.srv", reason="generated messages not on the path (catkin devel space)")
    import socket
    import rospy
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOME=os.path.join(REPO, ".ws", "ros_home"),
               PATH="/usr/bin:" + os.environ.get("PATH", ""))
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    node = None
    try:
        t_up = time.monotonic() + 60
        while time.monotonic() < t_up:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1.0).close()
                break
            except OSError:
                time.sleep(0.3)
        chat = settings()["chat"]
        params = ["_osmag_file:=%s" % DEMO, "_backend:=openai", "_mode:=one_stage", "_max_rooms:=1",
                  "_max_nodes_per_room:=1", "_max_output_tokens:=120", "_cache_dir:=none", "_response_cache:=false",
                  "_request_timeout_s:=300.0", "_fallback_reserve_s:=5.0", "_chat:=%s" % json.dumps(chat)]
        node = subprocess.Popen(["/usr/bin/python3", os.path.join(REPO, "scripts", "retrieval_server")] + params,
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
        os.environ["ROS_MASTER_URI"] = env["ROS_MASTER_URI"]
        rospy.init_node("test_real_llm", anonymous=True, disable_signals=True)
        try:
            rospy.wait_for_service("retrieve_nodes", timeout=180.0)
        except rospy.ROSException:
            if node.poll() is not None:
                pytest.fail("retrieval_server exited %s: %s" % (node.returncode, node.stdout.read()[-3000:]))
            raise
        call = rospy.ServiceProxy("retrieve_nodes", srvmod.RetrieveNodes)
        t0 = time.monotonic()
        r = call(query="coffee machine", mode="", max_rooms=0, max_nodes_per_room=0, robot_level="1",
                 exclude_node_ids=[], searched_room_ids=[], timeout_s=290.0)
        wall = time.monotonic() - t0
        REPORT["service"] = {"outcome": int(r.outcome), "backend": r.backend, "fallback": r.fallback_used,
                             "tokens_in": r.tokens_in, "tokens_out": r.tokens_out, "latency_s": round(r.latency_s, 2),
                             "wall_s": round(wall, 2), "rooms": [n.room_name for n in r.nodes], "notes": list(r.notes)}
        _write_report()
        assert r.outcome == 0 and not r.fallback_used and r.backend == "openai:gemma-3-270m", r.message
        assert r.tokens_in > 0 and r.tokens_out > 0 and len(r.nodes) >= 1
    finally:
        for p in (node, core):
            if p is not None and p.poll() is None:
                p.terminate()
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()
