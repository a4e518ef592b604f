"""osmag_llm.evaluation.plots: the retrieval plots of a real report and the episode floor plans (PNG files read
back: size, the scheme colours of what was drawn), atomic writes, refusing to write over an input, bad input."""
import os

import pytest

from conftest import DEMO_MAP
from osmag_llm.evaluation import evaluate_retrieval, parse_queries
from osmag_llm.map import load_map
from osmag_llm.monitoring.colors import rgb, status_rgb
from osmag_llm.retrieval.result import ResponseNode, RetrievalResult

plots = pytest.importorskip("osmag_llm.evaluation.plots")
pytest.importorskip("matplotlib")


def _n(room, label, rank):
    return ResponseNode(room_id="r" + room, room_name=room, level="1", node_id="o" + label, kind="object",
                        label=label, x=0.0, y=0.0, rank=rank)


class Scripted(object):
    def __init__(self, answers):
        self.answers = answers

    def retrieve(self, query, max_rooms=0):
        res = RetrievalResult(query=query, nodes=self.answers[query], backend="scripted")
        res.latency_s = 0.001 * (1 + len(query))
        return res


def _report():
    qs = parse_queries([
        {"query": "kettle", "kind": "static", "object": "kettle", "rooms": ["kitchen"]},
        {"query": "sofa", "kind": "static", "object": "sofa", "rooms": ["lounge"]},
        {"query": "pillow", "kind": "unmapped", "object": "pillow", "rooms": ["lounge"]},
    ])
    ans = {"kettle": [_n("kitchen", "kettle", 1)], "sofa": [_n("kitchen", "sink", 1), _n("lounge", "sofa", 2)],
           "pillow": [_n("office", "desk", 1)]}
    return evaluate_retrieval(Scripted(ans), qs, ks=(1, 3), meta={"map": "demo_building.osm"}).to_dict()


def _pixels(path):
    import matplotlib.image as mpimg
    return mpimg.imread(path)


def _has_colour(img, c, tol=0.03):
    import numpy as np
    d = np.abs(img[:, :, :3] - np.array(c, dtype=img.dtype)).max(axis=2)
    return int((d < tol).sum())


def test_retrieval_plots_draw_the_report(tmp_path):
    rep = _report()
    assert rep["summary"]["static"]["success@1"] == 0.5     # the report is real: kettle right, sofa at rank 2
    out = plots.retrieval_plots(rep, str(tmp_path / "plots"))
    assert [os.path.basename(p) for p in out] == ["retrieval_success_at_k.png", "retrieval_mrr.png",
                                                  "retrieval_latency.png"]
    img = _pixels(out[0])
    assert img.shape[1] == 800 and img.shape[0] == 400
    assert _has_colour(img, rgb("plan")) > 500 and _has_colour(img, rgb("searched")) > 500   # k=1 and k=3 bars
    assert _has_colour(_pixels(out[2]), rgb("searched")) > 200                               # histogram bars
    assert not [f for f in os.listdir(str(tmp_path / "plots")) if ".tmp" in f]


def test_retrieval_report_errors(tmp_path):
    with pytest.raises(plots.PlotError, match='"summary" missing'):
        plots.retrieval_plots({"ks": [1], "queries": []}, str(tmp_path))
    bad = _report()
    bad["queries"][1]["latency_s"] = "slow"
    with pytest.raises(plots.PlotError, match=r"queries\[1\]/latency_s"):
        plots.retrieval_plots(bad, str(tmp_path))
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(plots.PlotError, match="not a directory"):
        plots.retrieval_plots(_report(), str(f))


def _episode(found=True):
    return {"name": "kettle", "query": "kettle", "found": found, "level": "1", "start": [4.0, 8.0, 0.0],
            "path": [[10.0, 8.0], [16.0, 13.0], [21.0, 14.0]],
            "visits": [{"x": 16.0, "y": 14.0, "status": "not_found", "rank": 1, "label": "counter"},
                       {"x": 21.0, "y": 14.5, "status": "found" if found else "navigation_failed", "rank": 2}],
            "objects": [[21.5, 14.8]], "found_at": [21.5, 14.8] if found else None}


def test_episode_plot_shows_path_visits_and_object(tmp_path):
    m = load_map(DEMO_MAP)
    floors = {"1": plots.floor_plan(m, "1"), "2": plots.floor_plan(m, "2")}
    out = plots.episode_plots([_episode(True), _episode(False)], floors, str(tmp_path))
    assert [os.path.basename(p) for p in out] == ["episode_001_kettle.png", "episode_002_kettle.png"]
    ok, bad = _pixels(out[0]), _pixels(out[1])
    assert _has_colour(ok, rgb("plan")) > 100                     # the path driven
    assert _has_colour(ok, status_rgb("not_found")) > 20          # visited, not there
    assert _has_colour(ok, rgb("found")) > 20                     # found node + object star
    assert _has_colour(bad, status_rgb("navigation_failed")) > 20
    assert _has_colour(bad, rgb("found")) == 0                    # nothing green when not found
    assert _has_colour(ok, rgb("room")) > 200                     # the floor plan


def test_episode_errors_name_the_episode_and_field(tmp_path):
    m = load_map(DEMO_MAP)
    floors = {"1": plots.floor_plan(m, "1")}
    ep = _episode()
    ep["path"][1] = [1.0]
    with pytest.raises(plots.PlotError, match=r"episode 0 \(kettle\): path\[1\]: not a point"):
        plots.episode_plots([ep], floors, str(tmp_path))
    ep = _episode()
    del ep["start"]
    with pytest.raises(plots.PlotError, match="start: missing"):
        plots.episode_plots([ep], floors, str(tmp_path))
    ep = _episode()
    ep["level"] = "7"
    with pytest.raises(plots.PlotError, match="level '7' has no floor plan"):
        plots.episode_plots([ep], floors, str(tmp_path))
    with pytest.raises(plots.PlotError, match="no area on level '9'"):
        plots.floor_plan(m, "9")


def test_never_writes_over_an_input(tmp_path):
    m = load_map(DEMO_MAP)
    target = tmp_path / "episode_001_kettle.png"
    target.write_bytes(b"input data")
    with pytest.raises(plots.PlotError, match="is an input of this run"):
        plots.episode_plots([_episode()], {"1": plots.floor_plan(m, "1")}, str(tmp_path), inputs=[str(target)])
    assert target.read_bytes() == b"input data"


def test_matplotlib_only_imported_by_plots():
    import subprocess
    import sys
    code = ("import sys; import osmag_llm.evaluation, osmag_llm.evaluation.plots, osmag_llm.monitoring.panel; "
            "print('matplotlib' in sys.modules)")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([p for p in sys.path if p])
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.stdout.strip() == "False", out.stderr


def test_visits_on_other_levels_are_left_out(tmp_path):
    m = load_map(DEMO_MAP)
    ep = _episode()
    ep["visits"].append({"x": 25.0, "y": 5.0, "status": "skipped_other_level", "rank": 3, "level": "2"})
    out = plots.episode_plots([ep], {"1": plots.floor_plan(m, "1")}, str(tmp_path))
    assert _has_colour(_pixels(out[0]), status_rgb("skipped_other_level")) == 0


def test_search_record_of_an_executive_result(tmp_path):
    from osmag_llm.executive import types as t
    n1 = t.ResponseNode("r1", "kitchen", "1", "o1", "object", "kettle", 16.0, 14.0, rank=1)
    n2 = t.ResponseNode("r2", "pantry", "1", "o2", "object", "kettle", 12.0, 16.0, rank=2)
    res = t.SearchResult(found=True, visits=[t.Visit(n1, t.SEARCHED), t.Visit(n2, t.FOUND)],
                         detection=t.DetectResult(True, position=(12.1, 16.2, 0.9)))
    rec = plots.search_record("kettle", "find the kettle", (4.0, 8.0, "1"), [(6.0, 9.0), (12.0, 16.0)], res,
                              [(12.0, 16.2)], "1")
    assert rec["found_at"] == [12.1, 16.2] and [v["status"] for v in rec["visits"]] == ["not_found", "found"]
    assert rec["path"] == [[6.0, 9.0], [12.0, 16.0]] and rec["start"] == [4.0, 8.0]
    out = plots.episode_plots([rec], {"1": plots.floor_plan(load_map(DEMO_MAP), "1")}, str(tmp_path))
    assert os.path.basename(out[0]) == "episode_001_find_the_kettle.png"


# ---- the two flags -------------------------------------------------------------------------------------------
def _cli(*args):
    import subprocess
    import sys
    from conftest import REPO
    r = subprocess.run([sys.executable] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=300, cwd=REPO, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
    return r.returncode, r.stdout, r.stderr


def test_osmag_eval_plots_flag(tmp_path):
    from conftest import REPO
    from osmag_llm.retrieval.embedder import ModelDirError, check_model_dir, default_model_dir, runtime_missing
    if runtime_missing():
        pytest.skip("offline retriever needs %s" % runtime_missing())
    try:
        check_model_dir(default_model_dir())
    except ModelDirError as e:
        pytest.skip("no offline model: %s" % e)
    osmag = os.path.join(REPO, "scripts", "osmag")
    queries = os.path.join(REPO, "maps", "demo_building_queries.json")
    rc, out, err = _cli(osmag, "eval", DEMO_MAP, queries, "--plots", str(tmp_path / "p"), "-q", "--cache-dir", "none")
    assert rc == 0, err
    assert sorted(os.listdir(str(tmp_path / "p"))) == ["retrieval_latency.png", "retrieval_mrr.png",
                                                       "retrieval_success_at_k.png"]
    assert "osmag eval: plot" in err
    rc, out, err = _cli(osmag, "eval", DEMO_MAP, queries, "--plots", DEMO_MAP, "-q")
    assert rc == 1 and err.strip() == "osmag eval: error: --plots: %s: exists and is not a directory" % DEMO_MAP
    assert out == ""                       # refused before the run


def test_eval_sim_search_png_flag(tmp_path):
    from conftest import REPO
    from osmag_llm.evaluation.planner_client import find_planner
    if not find_planner(""):
        pytest.skip("osmag_plan is not built")
    script = os.path.join(REPO, "scripts", "eval_sim_search")
    rc, out, err = _cli(script, "--limit", "2", "--no-sweep", "-q", "--png", str(tmp_path / "png"))
    assert rc == 0, err
    files = sorted(os.listdir(str(tmp_path / "png")))
    assert len(files) == 2 and all(f.startswith("episode_00") and f.endswith(".png") for f in files)
    img = _pixels(str(tmp_path / "png" / files[0]))
    assert _has_colour(img, rgb("plan")) > 50 and _has_colour(img, rgb("room")) > 200
