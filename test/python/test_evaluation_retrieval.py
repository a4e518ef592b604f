"""osmag_llm.evaluation.retrieval_eval + report + ``osmag eval``: scoring of retrieval answers (a stand-in
retriever), and a real run of the offline retriever on the demo map asserting the rates docs/retrieval.md reports.

The real run needs onnxruntime + tokenizers and the model directory (tools/setup.d/50-minilm.sh), found as the
retrieval tests find it (``default_model_dir()``: $OSMAG_MODEL_DIR, .ws/models/all-MiniLM-L6-v2, the user cache);
it skips with a message without.  Run with ``-s`` to print the table.
"""
import json
import os
import subprocess
import sys

import pytest

from conftest import DEMO_MAP, REPO
from osmag_llm.evaluation import evaluate_retrieval, load_queries, parse_queries, report_json, report_markdown
from osmag_llm.evaluation.report import navigation_json, navigation_markdown
from osmag_llm.evaluation.metrics import Episode
from osmag_llm.retrieval.result import BACKEND_ERROR, ResponseNode, RetrievalResult

DEMO_Q = os.path.join(REPO, "maps", "demo_building_queries.json")
OSMAG = [sys.executable, os.path.join(REPO, "scripts", "osmag")]


def _n(room, kind, label, level="1"):
    return ResponseNode(room_id="r" + room.replace(" ", "") + level, room_name=room, level=level, node_id="o" + label[:4],
                        kind=kind, label=label, x=0.0, y=0.0)


class FakeRetriever(object):
    """Scripted answers by query text."""

    def __init__(self, answers):
        self.answers = answers

    def retrieve(self, query, max_rooms=0):
        a = self.answers[query]
        if a is None:
            return RetrievalResult(query=query, outcome=BACKEND_ERROR, message="server down")
        return RetrievalResult(query=query, nodes=a, backend="fake")


QUERIES = parse_queries([
    {"query": "kettle", "kind": "static", "object": "kettle", "rooms": ["kitchen"]},
    {"query": "sink", "kind": "static", "object": "sink", "rooms": ["kitchen", "1F restroom"]},
    {"query": "sink on floor 2", "kind": "constrained", "object": "sink", "rooms": ["2F restroom"], "level": "2"},
    {"query": "screwdriver", "kind": "viewpoint_only", "object": "screwdriver", "rooms": ["robotics lab"]},
    {"query": "pillow", "kind": "unmapped", "object": "pillow", "rooms": ["lounge"]},
    {"query": "stapler", "kind": "unmapped", "object": "stapler", "rooms": ["copy room"]},
])
ANSWERS = {
    "kettle": [_n("kitchen", "object", "kettle"), _n("kitchen", "object", "toaster"), _n("pantry", "room", "pantry")],
    # first room wrong, second right, and the node there names the object
    "sink": [_n("lounge", "object", "sofa"), _n("1F restroom", "object", "sink")],
    # right name, wrong level, then the right one at rank 2 (but only a bare room: no node hit)
    "sink on floor 2": [_n("2F restroom", "object", "sink", "1"), _n("2F restroom", "room", "2F restroom", "2")],
    "screwdriver": [_n("robotics lab", "viewpoint", "workbench, screwdrivers, oscilloscope")],
    "pillow": [_n("office 101", "object", "desk"), _n("kitchen", "object", "sink"), _n("lounge", "object", "sofa")],
    "stapler": None,   # the backend failed: a miss at every k
}


def test_scores_and_summary_by_hand():
    rep = evaluate_retrieval(FakeRetriever(ANSWERS), QUERIES, ks=(3, 1, 2))
    assert rep.ks == [1, 2, 3]
    by_q = {s.q.query: s for s in rep.scores}
    assert [by_q[q].rank for q in ("kettle", "sink", "sink on floor 2", "screwdriver", "pillow", "stapler")] == \
        [1, 2, 2, 1, 3, None]
    assert by_q["kettle"].node_hit and by_q["sink"].node_hit and by_q["screwdriver"].node_hit
    assert by_q["sink on floor 2"].node_hit is False     # the sink node is on level 1
    assert by_q["pillow"].node_hit is None                # not applicable to unmapped
    assert by_q["stapler"].outcome == "BACKEND_ERROR" and by_q["stapler"].rooms == []
    s = rep.summary
    assert list(s) == ["static", "constrained", "viewpoint_only", "unmapped", "all"]
    assert s["static"]["first_room"] == 0.5 and s["static"]["success@2"] == 1.0
    assert s["static"]["mrr"] == pytest.approx(0.75)
    assert s["constrained"]["first_room"] == 0.0 and s["constrained"]["mrr"] == 0.5
    assert s["unmapped"]["success@2"] == 0.0 and s["unmapped"]["success@3"] == 0.5
    assert s["unmapped"]["mrr"] == pytest.approx((1.0 / 3) / 2) and s["unmapped"]["node_n"] == 0
    assert s["all"]["n"] == 6 and s["all"]["first_room_count"] == 2 and s["all"]["errors"] == 1
    # MRR over all = (1 + 1/2 + 1/2 + 1 + 1/3 + 0) / 6
    assert s["all"]["mrr"] == pytest.approx((1 + 0.5 + 0.5 + 1 + 1.0 / 3) / 6)
    assert s["all"]["node_hit"] == pytest.approx(3.0 / 4) and s["all"]["node_n"] == 4
    assert [m.q.query for m in rep.misses()] == ["sink", "sink on floor 2", "pillow", "stapler"]


def test_fallbacks_and_invalid_ids_are_counted_per_query_and_kind():
    """An LLM answer that fell back, or whose raw output named ids not in the map, is visible in the report."""
    class Llm(FakeRetriever):
        def retrieve(self, query, max_rooms=0):
            res = FakeRetriever.retrieve(self, query, max_rooms)
            if query == "kettle":
                res.invalid_ids, res.fallback_used = 2, True
            if query == "sink":
                res.invalid_ids = 1
            return res
    rep = evaluate_retrieval(Llm(ANSWERS), QUERIES, ks=(1,))
    by_q = {d["query"]: d for d in rep.to_dict()["queries"]}
    assert by_q["kettle"]["invalid_ids"] == 2 and by_q["kettle"]["fallback_used"] is True
    assert by_q["pillow"]["invalid_ids"] == 0 and by_q["pillow"]["fallback_used"] is False
    s = rep.summary
    assert (s["static"]["invalid_ids"], s["static"]["fallbacks"]) == (3, 1)
    assert (s["unmapped"]["invalid_ids"], s["unmapped"]["fallbacks"]) == (0, 0)
    assert (s["all"]["invalid_ids"], s["all"]["fallbacks"]) == (3, 1)


def test_reports():
    rep = evaluate_retrieval(FakeRetriever(ANSWERS), QUERIES, ks=(1, 3), meta={"map": "x.osm"})
    md = report_markdown(rep)
    assert "| kind | n | first room | success@3 | MRR | node hit |" in md
    assert "| static | 2 | 1/2 (50.0 %) | 100.0 % | 0.750 | 100.0 % (n=2) |" in md
    assert "| unmapped | 2 | 0/2 (0.0 %) | 50.0 % | 0.167 | – |" in md
    assert "| unmapped | stapler | (BACKEND_ERROR) | copy room | – |" in md
    assert "Misses" not in report_markdown(rep, misses=False)
    d = json.loads(report_json(rep))
    assert d["meta"]["map"] == "x.osm" and d["ks"] == [1, 3] and len(d["queries"]) == 6
    assert d["queries"][1]["returned_rooms"] == ["lounge", "1F restroom"] and d["queries"][1]["rank"] == 2
    with pytest.raises(ValueError):
        evaluate_retrieval(FakeRetriever(ANSWERS), QUERIES, ks=(0,))


def test_navigation_report():
    eps = [Episode(True, 10.0, 12.5, 2, "kettle"), Episode(False, 5.0, 20.0, 6, "mug")]
    md = navigation_markdown(eps)
    assert "| kettle | yes | 10.00 | 12.50 | 0.800 | 2 |" in md and "SPL 0.400" in md and "SR 50.0 %" in md
    assert json.loads(navigation_json(eps))["summary"]["spl"] == pytest.approx(0.4)


def _run(*args):
    r = subprocess.run(OSMAG + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                       timeout=300, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
    return r.returncode, r.stdout, r.stderr


def test_cli_bad_query_file_is_one_error_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps([{"query": "kettle", "kind": "moved", "object": "kettle", "rooms": ["kitchen"]}]))
    rc, out, err = _run("eval", DEMO_MAP, str(bad))
    assert rc == 1 and out == ""
    assert err.strip() == ("osmag eval: error: %s: entry 0 ('kettle'): field 'kind': 'moved' is not one of static, "
                           "constrained, viewpoint_only, unmapped, relocated" % bad)
    unknown_room = tmp_path / "room.json"
    unknown_room.write_text(json.dumps([{"query": "kettle", "kind": "static", "object": "kettle", "rooms": ["kichen"]}]))
    rc, _, err = _run("eval", DEMO_MAP, str(unknown_room))
    assert rc == 1 and "'kichen' is not an area name of the map" in err and "Traceback" not in err


def test_cli_refuses_to_overwrite_its_inputs(tmp_path):
    import shutil
    m = str(tmp_path / "m.osm")
    q = str(tmp_path / "q.json")
    shutil.copy(DEMO_MAP, m)
    shutil.copy(DEMO_Q, q)
    before = (open(m, "rb").read(), open(q, "rb").read())
    for opt, target, what in (("--json", q, "query file"), ("--markdown", m, "map"), ("--json", m, "map")):
        rc, out, err = _run("eval", m, q, opt, target)
        assert rc == 1 and out == "", (opt, target, err)
        assert err.strip() == "osmag eval: error: %s %s: is the %s (an input); refusing to overwrite it" % (
            opt, target, what)
    assert (open(m, "rb").read(), open(q, "rb").read()) == before


def test_cli_missing_model_dir(tmp_path):
    rc, out, err = _run("eval", DEMO_MAP, DEMO_Q, "--model-dir", str(tmp_path / "nothing"), "--cache-dir", "none")
    assert rc == 1 and err.startswith("osmag eval: error: offline retriever unusable") and "Traceback" not in err


# ---- the real offline run --------------------------------------------------------------------------------------
def _model_dir():
    from osmag_llm.retrieval.embedder import ModelDirError, check_model_dir, default_model_dir, runtime_missing
    miss = runtime_missing()
    if miss:
        pytest.skip("offline retriever needs the Python package '%s' (tools/python_requirements.txt)" % miss)
    d = default_model_dir()
    try:
        check_model_dir(d)
    except ModelDirError as e:
        pytest.skip("offline model dir absent: %s" % e)
    return d


def test_offline_demo_map_rates(tmp_path, record_property):
    from osmag_llm.retrieval import RetrievalConfig, Retriever
    rt = Retriever(DEMO_MAP, RetrievalConfig(model_dir=_model_dir(), cache_dir=str(tmp_path), response_cache=False))
    rep = evaluate_retrieval(rt, load_queries(DEMO_Q), ks=(1, 3), meta={"map": "demo_building.osm"})
    print("\n" + report_markdown(rep))
    s = rep.summary
    for kind, row in s.items():
        record_property("eval_%s_first_room" % kind, "%d/%d" % (row["first_room_count"], row["n"]))
    assert s["all"]["n"] == 79 and s["all"]["errors"] == 0
    # the rates docs/retrieval.md reports (33/33, 18/18, 15/15, 11/13) with the retrieval tests' margins
    assert s["static"]["first_room"] >= 0.95
    assert s["constrained"]["first_room"] >= 0.95
    assert s["viewpoint_only"]["first_room"] >= 0.8
    assert s["unmapped"]["first_room"] >= 0.6
    for kind in ("static", "constrained", "viewpoint_only"):
        assert s[kind]["success@3"] >= s[kind]["first_room"] and s[kind]["node_hit"] >= 0.9, (kind, s[kind])
    assert s["all"]["mrr"] >= s["all"]["first_room"]


def test_cli_offline_run(tmp_path):
    _model_dir()
    js, md = str(tmp_path / "r.json"), str(tmp_path / "r.md")
    rc, out, err = _run("eval", DEMO_MAP, DEMO_Q, "--k", "1", "2", "3", "--json", js, "--markdown", md,
                        "--cache-dir", str(tmp_path))
    assert rc == 0, err
    assert "| kind | n | first room | success@2 | success@3 | MRR | node hit |" in out
    assert "| static | 33 | 33/33 (100.0 %)" in out
    d = json.load(open(js))
    assert d["ks"] == [1, 2, 3] and d["summary"]["all"]["n"] == 79 and d["meta"]["backend"] == "offline"
    assert open(md).read().startswith("## Retrieval evaluation: `demo_building.osm`")
    rc, out, _ = _run("eval", DEMO_MAP, DEMO_Q, "--json", "-", "-q", "--cache-dir", str(tmp_path))
    assert rc == 0 and json.loads(out)["summary"]["static"]["n"] == 33
