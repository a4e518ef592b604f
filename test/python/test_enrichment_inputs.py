"""osmag_llm.enrichment inputs: instances (JSON, PLY, NPY), filters, merging, the scan alignment, keyframes, the
VLM-answer parser and the offline room description."""
import json
import math
import os
import struct

import pytest

from osmag_llm.enrichment import EnrichInputError, InstanceFilter, parse_object_list, read_instances, read_keyframes
from osmag_llm.enrichment.instances import filter_instances, merge_duplicates, normalize_label, read_points
from osmag_llm.enrichment.room_summary import LlmSummarizer, OfflineSummarizer, RoomContents, clean_description
from osmag_llm.enrichment.scan_alignment import (ScanAlignment, parse_floor_heights, parse_transform,
                                                 transform_from_pairs)
from osmag_llm.enrichment.viewpoints import Keyframe, heading_of_rotation, quaternion_to_matrix, subsample

from conftest import DATA

FIX = os.path.join(DATA, "enrichment")


def _write(tmp_path, name, obj):
    p = tmp_path / name
    p.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return str(p)


# ---- instances -------------------------------------------------------------------------------------------------
def test_read_fixture_instances():
    insts = read_instances(os.path.join(FIX, "instances.json"))
    assert len(insts) == 11
    by = {i.instance_id: i for i in insts}
    assert by["9"].label == "coffee machine"           # normalised from Coffee_Machine
    t = by["8"]                                         # centroid and extent from toaster.ply
    assert t.n_points == 8
    assert t.centroid == pytest.approx((0.0, -3.0, 0.9), abs=1e-4)
    assert t.extent == pytest.approx((0.2, 0.2, 0.1), abs=1e-4)


def test_filter_and_merge():
    insts = read_instances(os.path.join(FIX, "instances.json"))
    kept, dropped = filter_instances(insts, InstanceFilter())
    reasons = {d.what.split()[0]: d.code for d in dropped}
    assert reasons == {"4": "structural", "5": "low_score", "10": "too_large", "11": "too_small"}
    merged, absorbed = merge_duplicates(kept, 0.5)
    assert [d.what for d in absorbed] == ["2 'kettle'"]
    k = [i for i in merged if i.label == "kettle"][0]
    assert k.merged_ids == ["1", "2"] and k.id_text == "1+2" and k.score == 0.9
    w1, w2 = 0.9, 0.6
    assert k.centroid[0] == pytest.approx((w1 * 3.0 + w2 * 3.05) / (w1 + w2))
    # different labels or too far: not merged
    assert len(merge_duplicates(kept, 0.01)[0]) == len(kept)
    assert len(merge_duplicates(kept, 0)[0]) == len(kept)


def test_structural_list_is_configurable():
    insts = read_instances(os.path.join(FIX, "instances.json"))
    kept, dropped = filter_instances(insts, InstanceFilter(structural=("Microwave",), min_score=0.0, min_size_m=0,
                                                           max_size_m=0))
    assert [d.what for d in dropped] == ["3 'microwave'"]
    assert "wall" in [i.label for i in kept]


def test_points_npy_and_binary_ply(tmp_path):
    np = pytest.importorskip("numpy")
    a = np.array([[1.0, 2.0, 3.0, 9.0], [3.0, 4.0, 5.0, 9.0]])
    np.save(str(tmp_path / "p.npy"), a)
    assert read_points(str(tmp_path / "p.npy")) == [(1.0, 2.0, 3.0), (3.0, 4.0, 5.0)]
    hdr = ("ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
           "property float z\nproperty uchar red\nelement face 0\nproperty list uchar int vertex_indices\n"
           "end_header\n").encode()
    body = struct.pack("<fffB", 1, 2, 3, 7) + struct.pack("<fffB", 5, 6, 7, 7)
    (tmp_path / "p.ply").write_bytes(hdr + body)
    assert read_points(str(tmp_path / "p.ply")) == [(1.0, 2.0, 3.0), (5.0, 6.0, 7.0)]
    path = _write(tmp_path, "i.json", [{"instance_id": 1, "label": "box", "points": "p.npy"}])
    i = read_instances(path)[0]
    assert i.centroid == (2.0, 3.0, 4.0) and i.extent == (2.0, 2.0, 2.0) and i.score == 1.0


@pytest.mark.parametrize("doc,entry,field", [
    ([{"label": "cup", "centroid": [0, 0, 0]}], "instance #0", "instance_id"),
    ([{"instance_id": 3, "centroid": [0, 0, 0]}], "instance #0 (instance_id 3)", "label"),
    ([{"instance_id": 3, "label": "cup", "centroid": [0, 0]}], "instance #0 (instance_id 3)", "centroid"),
    ([{"instance_id": 3, "label": "cup", "centroid": [0, "a", 0]}], "instance #0 (instance_id 3)", "centroid"),
    ([{"instance_id": 3, "label": "cup"}], "instance #0 (instance_id 3)", "centroid"),
    ([{"instance_id": 1, "label": "a", "centroid": [0, 0, 0]},
      {"instance_id": 2, "label": "cup", "score": 1.5, "centroid": [0, 0, 0]}], "instance #1 (instance_id 2)", "score"),
    ([{"instance_id": 1, "label": "a", "centroid": [0, 0, 0]},
      {"instance_id": 1, "label": "b", "centroid": [0, 0, 0]}], "instance #1 (instance_id 1)", "instance_id"),
    ([{"instance_id": 3, "label": "cup", "points": "missing.ply"}], "instance #0 (instance_id 3)", "points"),
    ([{"instance_id": 3, "label": "cup", "points": "x.txt"}], "instance #0 (instance_id 3)", "points"),
    ([{"instance_id": 3, "label": "cup", "centroid": [0, 0, 0], "level": {}}], "instance #0 (instance_id 3)", "level"),
])
def test_bad_instances_name_file_entry_field(tmp_path, doc, entry, field):
    path = _write(tmp_path, "bad.json", doc)
    with pytest.raises(EnrichInputError) as ei:
        read_instances(path)
    msg = str(ei.value)
    assert msg.startswith(path + ": " + entry + ": field '%s': " % field), msg
    assert "\n" not in msg


@pytest.mark.parametrize("text,what", [("", "not valid JSON"), ("{\"a\": 1}", "expected a JSON list"),
                                       ("[1, 2]", "instance #0: must be an object")])
def test_bad_instance_files(tmp_path, text, what):
    path = _write(tmp_path, "bad.json", text)
    with pytest.raises(EnrichInputError, match=what):
        read_instances(path)
    with pytest.raises(EnrichInputError, match="cannot read"):
        read_instances(str(tmp_path / "nope.json"))


def test_normalize_label():
    assert normalize_label("  Coffee_Machine ") == "coffee machine"
    assert normalize_label("TV-stand") == "tv stand"


# ---- alignment ---------------------------------------------------------------------------------------------------
def test_transform_and_floor_heights():
    al = ScanAlignment(parse_transform("2,1,1.5707963267948966"), z_offset=0.5,
                       floor_heights=parse_floor_heights("1=0, 2=3.5"))
    assert al.xy(3.0, -1.0) == pytest.approx((3.0, 4.0))
    assert al.yaw(-math.pi / 2) == pytest.approx(0.0)
    assert al.yaw(math.pi) == pytest.approx(-math.pi / 2)
    assert al.level_of(0.5) == "1" and al.level_of(3.0) == "2" and al.level_of(2.5) == "1"
    assert al.level_of(-2.0) is None
    assert al.height_above_floor(3.5, "2") == pytest.approx(0.5)
    assert ScanAlignment().level_of(1.0) is None
    assert parse_transform("1,2,0.5,2").scale == 2.0
    for bad in ("1,2", "a,b,c", "1,2,3,-1", "1,2,nan"):
        with pytest.raises(ValueError, match="--transform"):
            parse_transform(bad)
    with pytest.raises(ValueError, match="LEVEL=HEIGHT"):
        parse_floor_heights("1:0")


def test_transform_from_pairs():
    t = parse_transform("2,1,0.3")
    pts = [(0.0, 0.0), (5.0, 1.0), (2.0, 7.0)]
    est, res = transform_from_pairs([(p, t.apply(p)) for p in pts])
    assert (est.x, est.y, est.yaw) == pytest.approx((2.0, 1.0, 0.3)) and max(res) < 1e-9


# ---- keyframes ---------------------------------------------------------------------------------------------------
def test_read_fixture_keyframes_headings():
    kfs = {k.kid: k for k in read_keyframes(os.path.join(FIX, "keyframes.json"))}
    assert len(kfs) == 8
    assert kfs["kf0"].yaw == pytest.approx(-math.pi / 2)
    assert (kfs["kf5"].x, kfs["kf5"].y, kfs["kf5"].z) == (1.0, -4.0, 1.2)
    assert abs(kfs["kf5"].yaw) == pytest.approx(math.pi)               # pose: optical axis along -x
    assert kfs["kf6"].yaw == pytest.approx(-math.pi / 4, abs=1e-6)     # quaternion
    assert kfs["kf7"].observed == "broom, Bucket"
    assert kfs["kf0"].image == os.path.join(FIX, "kf0.png")


def test_heading_of_rotation():
    yaw = 0.7
    q = (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))   # rotation about z only: the optical axis is vertical
    r = quaternion_to_matrix(*q)
    assert heading_of_rotation(r) == pytest.approx(yaw - math.pi / 2)   # then the image's up direction (-y) counts


def test_keyframes_csv(tmp_path):
    p = _write(tmp_path, "k.csv", "image,x,y,z,yaw,level\na.png,1,2,1.5,0.5,1\nb.jpg,1,2,,0.5,\n")
    kfs = read_keyframes(p)
    assert [(k.x, k.y, k.z, k.yaw, k.level) for k in kfs] == [(1.0, 2.0, 1.5, 0.5, "1"), (1.0, 2.0, 0.0, 0.5, None)]
    p = _write(tmp_path, "k2.csv", "image,x,y,yaw\na.png,1,oops,0\n")
    with pytest.raises(EnrichInputError) as ei:
        read_keyframes(p)
    assert str(ei.value).startswith(p + ": keyframe #0: field 'y': must be a number")


@pytest.mark.parametrize("row,field", [({"position": [0, 0, 0], "yaw": 0}, "image"),
                                       ({"image": "a.gif", "position": [0, 0, 0], "yaw": 0}, "image"),
                                       ({"image": "a.png", "yaw": 0}, "position"),
                                       ({"image": "a.png", "position": [0, 0, 0]}, "yaw"),
                                       ({"image": "a.png", "position": [0, 0, 0], "quaternion": [0, 0, 0]}, "quaternion"),
                                       ({"image": "a.png", "position": [0, 0, 0], "quaternion": [0, 0, 0, 0]},
                                        "quaternion"),
                                       ({"image": "a.png", "pose": [[1, 0, 0]]}, "pose")])
def test_bad_keyframes(tmp_path, row, field):
    p = _write(tmp_path, "k.json", [row])
    with pytest.raises(EnrichInputError) as ei:
        read_keyframes(p)
    assert str(ei.value).startswith(p + ": keyframe #0: field '%s': " % field), str(ei.value)


def test_subsample():
    kf = [Keyframe("a", "a.png", 0, 0, 0, 0.0), Keyframe("b", "b.png", 0.2, 0, 0, 0.1),
          Keyframe("c", "c.png", 0.2, 0, 0, 1.5), Keyframe("d", "d.png", 2.0, 0, 0, 0.0)]
    assert [k.kid for k in subsample(kf, 0.5, math.radians(30))] == ["a", "c", "d"]
    assert [k.kid for k in subsample(kf, 0.0, math.radians(30))] == ["a", "b", "c", "d"]


# ---- the VLM answer ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("text,items", [
    ("chair, desk, monitor", ["chair", "desk", "monitor"]),
    ("I see a kettle, a mug and two chairs.", ["kettle", "mug", "chairs"]),
    ("In this image, there are a desk, a monitor, and a chair on the left.", ["desk", "monitor", "chair"]),
    ("Cereal Box, cereal box; SHELF", ["cereal box", "shelf"]),
    ("- Chair\n- Desk\n1. Lamp\n* lamp", ["chair", "desk", "lamp"]),
    ("```json\n[\"Mug\", \"kettle\"]\n```", ["mug", "kettle"]),
    ('{"objects": ["TV", "sofa"]}', ["tv", "sofa"]),
    ("Here are the objects I can see: sofa, TV.", ["sofa", "tv"]),
    ("The objects in this image are: a bed and a pillow (white).", ["bed", "pillow"]),
    ("The image shows a fridge. There is also a sink.", ["fridge", "sink"]),
])
def test_parse_object_list(text, items):
    assert parse_object_list(text) == items


@pytest.mark.parametrize("text", ["", "   ", "Sorry, I cannot help with that.", "I'm sorry, no image was provided.",
                                  "%%%% ???", "none", None,
                                  "This is a long sentence about the weather today and many other things."])
def test_parse_object_list_unusable(text):
    assert parse_object_list(text) is None


# ---- room descriptions -------------------------------------------------------------------------------------------
def test_offline_description():
    d = OfflineSummarizer().describe(RoomContents("kitchen", "kitchen", "1", ["kettle", "fridge", "kettle"],
                                                  ["mug", "kettle"]))
    assert d == "Kitchen: a kitchen with kettle and fridge. Also seen here: mug."
    assert OfflineSummarizer().describe(RoomContents("", "office", "1", [], [])) == "This room: an office."


class _Chat(object):
    def __init__(self, text=None, exc=None):
        self.text, self.exc, self.messages = text, exc, None

    def complete(self, messages, max_tokens=None):
        self.messages = messages
        if self.exc:
            raise self.exc

        class R(object):
            pass
        r = R()
        r.text = self.text
        return r


def test_llm_description_and_fallback():
    from osmag_llm.llm import ChatTimeout
    room = RoomContents("pantry", "", "1", ["shelf"], ["broom"])
    chat = _Chat('Description: "A small pantry with a shelf. A broom stands here. It is dark."')
    s = LlmSummarizer(chat, "Room $name ($usage) level $level: $objects / $observed")
    assert s.describe(room) == "A small pantry with a shelf. A broom stands here."
    assert chat.messages[0]["content"] == "Room pantry (unknown) level 1: shelf / broom"
    s = LlmSummarizer(_Chat(exc=ChatTimeout("chat: no answer")), "x")
    assert s.describe(room) == "Pantry: a room with shelf. Also seen here: broom."
    assert "no answer" in s.last_warning
    s = LlmSummarizer(_Chat("  ``` ```"), "x")
    assert s.describe(room).startswith("Pantry:") and "unusable" in s.last_warning
    assert clean_description("x" * 10 + " " + "y" * 500).endswith(".")
