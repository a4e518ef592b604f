"""``osmag enrich`` end to end: instances + keyframes (real skimage images) + a FakeOpenAIServer VLM/LLM on a copy of
test/data/maps/semantic.osm; the written map reloads with the right nodes in the right rooms."""
import base64
import hashlib
import json
import logging
import math
import os
import shutil

import pytest

from osmag_llm.cli.main import main
from osmag_llm.enrichment import EnrichOptions, ScanAlignment, enrich, parse_transform, read_instances, write_result
from osmag_llm.enrichment.instances import Instance
from osmag_llm.enrichment.prompts import OBSERVED_OBJECTS, load_prompt
from osmag_llm.enrichment.viewpoints import Keyframe, VlmClient
from osmag_llm.map import load_map
from osmag_llm.testing.fake_openai import FakeOpenAIServer

from conftest import DATA

FIX = os.path.join(DATA, "enrichment")
TRANSFORM = "2,1,1.5707963267948966"          # osmag = R(90 deg) scan + (2, 1)
SECRET = "sk-enrich-SECRET-0123456789"
IMAGES = {"kf0": "coffee", "kf1": "camera", "kf2": "chelsea", "kf3": "astronaut", "kf4": "rocket",
          "kf5": "immunohistochemistry", "kf6": "hubble_deep_field", "kf7": "moon"}


def _sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


@pytest.fixture
def work(tmp_path):
    for name in ("instances.json", "toaster.ply", "keyframes.json"):
        shutil.copy(os.path.join(FIX, name), str(tmp_path / name))
    shutil.copy(os.path.join(DATA, "maps", "semantic.osm"), str(tmp_path / "semantic.osm"))
    return tmp_path


@pytest.fixture
def images(work):
    data = pytest.importorskip("skimage.data", reason="scikit-image is not installed")
    from osmag_llm.llm.images import encode_png_rgb
    import numpy as np
    out = {}
    for kid, fn in IMAGES.items():
        a = np.asarray(getattr(data, fn)())[::8, ::8]
        if a.ndim == 2:
            a = np.stack([a, a, a], axis=-1)
        png = encode_png_rgb(np.ascontiguousarray(a[:, :, :3].astype(np.uint8)))
        (work / ("%s.png" % kid)).write_bytes(png)
        out[kid] = base64.b64encode(png).decode("ascii")
    return out


def _osmag(sx, sy):
    return (2.0 - sy, 1.0 + sx)


def _room(m, s):
    return m.areas[s.room].name if s.room else None


def _run(work, *extra):
    return main(["enrich", str(work / "semantic.osm"), "--instances", str(work / "instances.json"),
                 "--transform", TRANSFORM] + list(extra))


def test_objects_offline(work, capsys):
    before = _sha(str(work / "semantic.osm"))
    assert _run(work, "--out", str(work / "out.osm")) == 0
    cap = capsys.readouterr()
    assert _sha(str(work / "semantic.osm")) == before            # input untouched
    assert "added: 5 object nodes, 0 viewpoint nodes, 2 room descriptions" in cap.out
    assert "skipped instance 7 'bench': outside every room at (20.00, 3.00) m" in cap.err
    m = load_map(str(work / "out.osm"))
    new = {s.label: s for s in m.semantic_nodes.values() if s.tags.get("semantic_osmAG:source") == "mask3d"}
    w1, w2 = 0.9, 0.6
    kettle = _osmag((w1 * 3.0 + w2 * 3.05) / (w1 + w2), (w1 * -1.0 + w2 * -1.1) / (w1 + w2))
    expect = {"kettle": (kettle, "kitchen"), "microwave": ((6.0, 5.0), "kitchen"), "toaster": ((5.0, 1.0), "kitchen"),
              "coffee machine": ((7.0, 1.0), "kitchen"), "cereal box": ((10.0, 2.0), "pantry")}
    assert set(new) == set(expect)
    for label, ((x, y), room) in expect.items():
        s = new[label]
        assert abs(s.x - x) < 1e-3 and abs(s.y - y) < 1e-3, (label, s.x, s.y, x, y)
        assert _room(m, s) == room and s.room_how == "name" and s.level == "1"
        assert s.kind == "object"
    assert new["kettle"].tags["semantic_osmAG:instance_id"] == "1+2"
    assert new["kettle"].z == pytest.approx(1.0) and new["toaster"].z == pytest.approx(0.9)
    assert new["kettle"].tags["semantic_osmAG:confidence"] == "0.900"
    # the old contents are kept, descriptions written (offline)
    labels = set(s.label for s in m.semantic_nodes.values())
    assert {"fridge", "sink", "shelf", "lost box"} <= labels
    kitchen = [a for a in m.areas.values() if a.name == "kitchen"][0]
    assert kitchen.description.startswith("Kitchen: a room with fridge, sink, kettle")
    assert not [w for w in m.warnings if w.code in ("semantic_no_room", "semantic_outside_room")
                and "-10" not in str(w)]


def test_rerun_adds_nothing_and_default_out_name(work, capsys):
    assert _run(work) == 0
    out = work / "semantic.enriched.osm"
    assert out.exists()
    n = len(load_map(str(out)).semantic_nodes)
    capsys.readouterr()
    assert main(["enrich", str(out), "--instances", str(work / "instances.json"), "--transform", TRANSFORM,
                 "--in-place", "--describe", "none"]) == 0
    cap = capsys.readouterr()
    assert "added: 0 object nodes" in cap.out and "instance exists 5" in cap.out
    assert len(load_map(str(out)).semantic_nodes) == n


def test_dry_run_writes_nothing(work, capsys):
    before = _sha(str(work / "semantic.osm"))
    assert _run(work, "--dry-run") == 0
    cap = capsys.readouterr()
    assert "would add (dry run): 5 object nodes" in cap.out and "validated, not written" in cap.out
    assert not (work / "semantic.enriched.osm").exists()
    assert _sha(str(work / "semantic.osm")) == before
    assert sorted(os.listdir(str(work))) == ["instances.json", "keyframes.json", "semantic.osm", "toaster.ply"]


def test_never_overwrites_input_without_in_place(work, capsys):
    before = _sha(str(work / "semantic.osm"))
    assert _run(work, "--out", str(work / "semantic.osm")) == 1
    err = capsys.readouterr().err
    assert "refusing to overwrite the input map" in err and "--in-place" in err
    assert _sha(str(work / "semantic.osm")) == before
    assert _run(work, "--in-place") == 0
    assert _sha(str(work / "semantic.osm")) != before
    assert len([s for s in load_map(str(work / "semantic.osm")).semantic_nodes.values()
                if s.tags.get("semantic_osmAG:source")]) == 5


def test_never_overwrites_its_other_inputs(work, capsys):
    """--out is none of the files read: instances, keyframes, transform pairs, an instance's point cloud."""
    (work / "pairs.txt").write_text("0 0 2 1\n1 0 2 2\n0 1 1 1\n")
    cases = [("instances.json", []), ("keyframes.json", ["--keyframes", str(work / "keyframes.json")]),
             ("toaster.ply", [])]
    for name, extra in cases:
        before = _sha(str(work / name))
        assert _run(work, "--out", str(work / name), *extra) == 1
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "refusing to overwrite it" in err and name in err, err
        assert _sha(str(work / name)) == before
    before = _sha(str(work / "pairs.txt"))
    assert main(["enrich", str(work / "semantic.osm"), "--instances", str(work / "instances.json"),
                 "--transform-pairs", str(work / "pairs.txt"), "--out", str(work / "pairs.txt")]) == 1
    assert "--transform-pairs file" in capsys.readouterr().err and _sha(str(work / "pairs.txt")) == before
    assert not (work / "semantic.enriched.osm").exists()


def test_an_unwritable_out_is_refused_before_the_work(work, capsys):
    (work / "adir").mkdir()
    for out, why in ((work / "adir", "is a directory"), (work / "no" / "x.osm", "no directory")):
        assert _run(work, "--out", str(out)) == 1
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and why in err and "osmag-tmp" not in err, err


@pytest.mark.parametrize("flag,value", [("--min-score", "nan"), ("--min-score", "1.5"), ("--min-size", "nan"),
                                        ("--max-size", "-1"), ("--merge-radius", "nan"), ("--merge-radius", "-1"),
                                        ("--kf-min-dist", "inf"), ("--timeout", "0"), ("--z-offset", "nan")])
def test_bad_thresholds_are_refused(work, capsys, flag, value):
    """A NaN threshold turned its filter off without a word: every numeric flag is finite and in its range."""
    with pytest.raises(SystemExit) as e:
        _run(work, flag, value, "--out", str(work / "o.osm"))
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "argument %s" % flag in err and value in err and not (work / "o.osm").exists()


def test_json_report(work, capsys):
    assert _run(work, "--json", "--out", str(work / "o.osm")) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["per_room"]["'kitchen' (way -400)"] == {"objects": 4, "viewpoints": 0}
    assert {s["code"] for s in rep["skipped"]} == {"structural", "low_score", "too_large", "too_small", "merged",
                                                   "outside"}


@pytest.mark.parametrize("doc,needle", [
    ([{"instance_id": 1, "label": "cup", "centroid": [0, 0]}], "instance #0 (instance_id 1): field 'centroid'"),
    ("{not json", "not valid JSON"),
])
def test_bad_instances_file_one_clear_error(work, capsys, doc, needle):
    p = work / "bad.json"
    p.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    assert main(["enrich", str(work / "semantic.osm"), "--instances", str(p)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("osmag enrich: error: %s: " % p) and needle in err
    assert "Traceback" not in err and not (work / "semantic.enriched.osm").exists()


def test_cli_argument_errors(work, capsys):
    assert main(["enrich", str(work / "semantic.osm")]) == 1
    assert "nothing to do" in capsys.readouterr().err
    assert _run(work, "--transform", "1,2") == 1
    assert "--transform: expected" in capsys.readouterr().err
    assert main(["enrich", str(work / "missing.osm"), "--instances", str(work / "instances.json")]) == 1
    assert "missing.osm" in capsys.readouterr().err


def _fake_script(images, calls):
    by_b64 = {b: k for k, b in images.items()}

    def script(req):
        content = req["messages"][0]["content"]
        if isinstance(content, list):
            url = [p for p in content if p.get("type") == "image_url"][0]["image_url"]["url"]
            kid = by_b64.get(url.split(",", 1)[1], "?")
            calls.append(kid)
            return {"kf0": {"content": "I see a kettle, a mug and two chairs."},
                    "kf2": {"status": 500},
                    "kf3": {"content": "Cereal Box, cereal box; shelf"},
                    "kf5": {"raw_body": "<html>oops</html>", "content_type": "text/html"},
                    "kf6": {"delay_s": 2.5, "content": "too late"}}.get(kid, {"content": "Sorry, I cannot help."})
        calls.append("text")
        if "Room name: kitchen" in content:
            return {"content": "The kitchen holds a kettle, a microwave and a toaster. A coffee machine is by the "
                               "wall. Nothing else."}
        return {"status": 500}
    return script


def test_viewpoints_and_descriptions_with_fake_vlm(work, images, capsys, caplog, monkeypatch):
    monkeypatch.setenv("OSMAG_ENRICH_TEST_KEY", SECRET)
    caplog.set_level(logging.DEBUG)
    calls = []
    before = _sha(str(work / "semantic.osm"))
    with FakeOpenAIServer(_fake_script(images, calls)) as srv:
        rc = _run(work, "--keyframes", str(work / "keyframes.json"), "--vlm", "openai", "--llm", "openai",
                  "--base-url", srv.base_url, "--model", "fake-llm", "--vlm-model", "fake-vlm",
                  "--api-key-env", "OSMAG_ENRICH_TEST_KEY", "--timeout", "1.0", "--retries", "0",
                  "--out", str(work / "out.osm"))
        reqs = srv.chat_requests
        headers = [r["headers"] for r in srv.requests]
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    assert _sha(str(work / "semantic.osm")) == before
    # kf1 subsampled, kf4 outside (no VLM call), kf7 has its answer in the keyframes file
    assert sorted(calls) == sorted(["kf0", "kf2", "kf3", "kf5", "kf6", "text", "text"])
    prompt = load_prompt(OBSERVED_OBJECTS)
    for r in reqs:
        c = r["messages"][0]["content"]
        if isinstance(c, list):
            assert r["model"] == "fake-vlm" and "response_format" not in r
            assert c[0] == {"type": "text", "text": prompt}
            url = c[1]["image_url"]["url"]
            assert url.startswith("data:image/png;base64,") and url.split(",", 1)[1] in images.values()
        else:
            assert r["model"] == "fake-llm" and "Objects mapped in the room:" in c
    kitchen_req = [r for r in reqs if isinstance(r["messages"][0]["content"], str)
                   and "Room name: kitchen" in r["messages"][0]["content"]][0]
    assert "toaster" in kitchen_req["messages"][0]["content"] and "mug" in kitchen_req["messages"][0]["content"]
    assert any(h.get("Authorization") == "Bearer " + SECRET for h in headers)     # the key was used ...
    logged = cap.out + cap.err + caplog.text
    assert SECRET not in logged                                                     # ... and never logged
    # every failure is a skipped node with a warning, never a crash
    assert "skipped keyframe kf2: VLM failed:" in cap.err and "HTTP 500" in cap.err
    assert "skipped keyframe kf5: VLM failed:" in cap.err
    assert "skipped keyframe kf6: VLM failed:" in cap.err and "no answer" in cap.err
    assert "skipped keyframe kf4: outside every room" in cap.err
    assert "viewpoints: 1/7: asking fake-vlm about kf0" in cap.err
    assert "Traceback" not in cap.err
    m = load_map(str(work / "out.osm"))
    vps = {s.label: s for s in m.semantic_nodes.values() if s.kind == "viewpoint" and s.tags.get("semantic_osmAG:source")}
    assert set(vps) == {"kettle, mug, chairs", "cereal box, shelf", "broom, bucket"}
    v = vps["kettle, mug, chairs"]
    assert abs(v.x - 4.0) < 1e-3 and abs(v.y - 3.0) < 1e-3 and _room(m, v) == "kitchen"
    assert v.yaw == pytest.approx(0.0, abs=1e-3) and v.z == pytest.approx(1.2)
    assert v.observed == ["kettle", "mug", "chairs"] and v.tags["semantic_osmAG:source"] == "vlm:fake-vlm"
    v = vps["cereal box, shelf"]
    assert abs(v.x - 10.0) < 1e-3 and abs(v.y - 4.0) < 1e-3 and _room(m, v) == "pantry"
    assert v.yaw == pytest.approx(math.pi / 2, abs=1e-3)
    v = vps["broom, bucket"]
    assert _room(m, v) == "pantry" and v.tags["semantic_osmAG:source"] == "keyframes"
    areas = {a.name: a for a in m.areas.values()}
    assert areas["kitchen"].description == ("The kitchen holds a kettle, a microwave and a toaster. "
                                            "A coffee machine is by the wall.")
    assert areas["pantry"].description.startswith("Pantry: a room with shelf and cereal box.")   # LLM 500: offline
    assert "LLM description failed" in cap.err


def test_vlm_none_uses_precomputed_answers_only(work, images, capsys):
    assert _run(work, "--keyframes", str(work / "keyframes.json"), "--out", str(work / "o.osm")) == 0
    err = capsys.readouterr().err
    assert "skipped keyframe kf0: no VLM (--vlm none)" in err
    m = load_map(str(work / "o.osm"))
    assert [s.label for s in m.semantic_nodes.values() if s.tags.get("semantic_osmAG:source") == "keyframes"] == \
        ["broom, bucket"]


class _BrokenVlm(VlmClient):
    name = "broken"

    def observe(self, image_path):
        raise RuntimeError("boom")


def test_pipeline_api_multilevel_and_broken_vlm():
    m = load_map(os.path.join(DATA, "maps", "multilevel.osm"))
    insts = [Instance("1", "printer", 0.9, (8.0, 2.0, 4.5)), Instance("2", "plant", 0.9, (2.0, 8.0, 0.4)),
             Instance("3", "rail", 0.9, (8.0, 8.0, 1.0))]
    kfs = [Keyframe("k", "/nonexistent.png", 8.0, 2.0, 1.0, 0.0)]
    rep = enrich(m, insts, kfs, ScanAlignment(), vlm=_BrokenVlm(), opts=EnrichOptions(describe="none"))
    codes = {s.what: s.code for s in rep.skipped}
    assert codes["1 'printer'"] == "ambiguous_level" and codes["2 'plant'"] == "ambiguous_level"
    assert codes["k"] == "ambiguous_level"
    assert [a.label for a in rep.added] == ["rail"] and rep.added[0].room == "'stairs' (way -330)"
    m = load_map(os.path.join(DATA, "maps", "multilevel.osm"))
    al = ScanAlignment(floor_heights={"1": 0.0, "2": 3.5})
    rep = enrich(m, insts, kfs, al, vlm=_BrokenVlm(), opts=EnrichOptions(describe="all"))
    assert [(a.label, a.room, a.level) for a in rep.added] == [("printer", "'office' (way -322)", "2"),
                                                               ("plant", "'hall_1' (way -311)", "1"),
                                                               ("rail", "'stairs' (way -330)", "1")]
    assert [s for s in rep.skipped if s.what == "k"][0].reason == "VLM failed: boom"
    m2 = write_result(m, "/nonexistent-dir/x.osm", dry_run=True)
    printer = [s for s in m2.semantic_nodes.values() if s.label == "printer"][0]
    assert m2.areas[printer.room].id == "-322" and printer.z == pytest.approx(1.0)
    assert set(rep.descriptions) == {"'office' (way -322)", "'hall_1' (way -311)", "'stairs' (way -330)"}


def test_transform_through_api_matches_cli_numbers(work):
    insts = read_instances(str(work / "instances.json"))
    m = load_map(str(work / "semantic.osm"))
    rep = enrich(m, insts, [], ScanAlignment(parse_transform(TRANSFORM)))
    toaster = [a for a in rep.added if a.label == "toaster"][0]
    assert (toaster.x, toaster.y) == pytest.approx((5.0, 1.0), abs=1e-6)
