"""LLM answer validation: schema, hallucinated ids, limits, duplicates, wrong types, non-JSON, fences, empty answers."""
import json
import os

import pytest

from osmag_llm.map import load_map
from osmag_llm.retrieval.mapindex import MapIndex, response_nodes
from osmag_llm.retrieval.schema import AnswerError, response_schema, validate_answer

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEMO = os.path.join(REPO, "maps", "demo_building.osm")


@pytest.fixture(scope="module")
def ix():
    return MapIndex(load_map(DEMO))


def room(ix, name):
    return [a for a in ix.rooms if a.name == name][0]


def nodes(ix, name):
    return [s.sid for s in ix.nodes_in(room(ix, name))]


def ans(*rooms, reasoning="because"):
    return json.dumps({"reasoning": reasoning, "rooms": [{"room_id": r, "nodes": n} for r, n in rooms]})


def test_valid_answer(ix):
    k = room(ix, "kitchen")
    kn = nodes(ix, "kitchen")
    p = validate_answer(ans((k.sid, kn[:2])), ix, 3, 3)
    assert [(r.room_sid, r.node_sids) for r in p.rooms] == [(k.sid, kn[:2])]
    assert p.reasoning == "because" and p.notes == []
    out = response_nodes(ix, [(r.room_sid, r.node_sids) for r in p.rooms])
    assert [n.rank for n in out] == [1, 2] and out[0].room_name == "kitchen"


def test_hallucinated_ids_dropped(ix):
    k = room(ix, "kitchen")
    kn = nodes(ix, "kitchen")
    p = validate_answer(ans((k.sid, ["o999999", kn[0], "v000000"]), ("r000000", [])), ix, 3, 3)
    assert [(r.room_sid, r.node_sids) for r in p.rooms] == [(k.sid, [kn[0]])]
    assert any("o999999" in n and "v000000" in n for n in p.notes)
    assert any("r000000" in n for n in p.notes)


def test_only_hallucinations_is_an_error(ix):
    with pytest.raises(AnswerError, match="r123456"):
        validate_answer(ans(("r123456", ["o1"])), ix, 3, 3)


def test_room_with_hallucinated_nodes_becomes_the_room(ix):
    k = room(ix, "kitchen")
    p = validate_answer(ans((k.sid, ["oabcdef"])), ix, 3, 3)
    assert p.rooms[0].node_sids == []
    out = response_nodes(ix, [(r.room_sid, r.node_sids) for r in p.rooms])
    assert out[0].kind == "room" and out[0].node_id == k.sid
    assert k.contains((out[0].x, out[0].y))


def test_more_than_three_rooms_cut(ix):
    names = ["kitchen", "lounge", "lobby", "pantry", "library"]
    p = validate_answer(ans(*[(room(ix, n).sid, nodes(ix, n)[:1]) for n in names]), ix, 3, 3)
    assert [r.room_sid for r in p.rooms] == [room(ix, n).sid for n in names[:3]]
    assert any("cut to 3 rooms" in n for n in p.notes)


def test_more_than_three_nodes_cut(ix):
    k = room(ix, "kitchen")
    kn = nodes(ix, "kitchen")
    assert len(kn) > 3
    p = validate_answer(ans((k.sid, kn)), ix, 3, 3)
    assert p.rooms[0].node_sids == kn[:3]
    p = validate_answer(ans((k.sid, kn)), ix, 2, 1)
    assert p.rooms[0].node_sids == kn[:1]


def test_duplicates_merged_and_dropped(ix):
    k = room(ix, "kitchen")
    kn = nodes(ix, "kitchen")
    p = validate_answer(ans((k.sid, [kn[0], kn[0], kn[1]]), (k.sid, [kn[1], kn[2]])), ix, 3, 3)
    assert len(p.rooms) == 1 and p.rooms[0].node_sids == kn[:3]


def test_node_moved_to_its_room(ix):
    k = room(ix, "kitchen")
    lounge_node = nodes(ix, "lounge")[0]
    p = validate_answer(ans((k.sid, [nodes(ix, "kitchen")[0], lounge_node])), ix, 3, 3)
    assert [r.room_sid for r in p.rooms] == [k.sid, room(ix, "lounge").sid]
    assert p.rooms[1].node_sids == [lounge_node]
    assert any("moved" in n for n in p.notes)


def test_room_name_instead_of_id(ix):
    p = validate_answer(ans(("Kitchen", [])), ix, 3, 3)
    assert p.rooms[0].room_sid == room(ix, "kitchen").sid
    assert any("read as" in n for n in p.notes)


def test_room_id_as_node_means_room(ix):
    s = room(ix, "server room")
    p = validate_answer(ans((s.sid, [s.sid])), ix, 3, 3)
    assert p.rooms[0].node_sids == []


@pytest.mark.parametrize("text", [
    '```json\n{"rooms": [{"room_id": "%s", "nodes": []}]}\n```',
    'Here you go:\n```\n{"rooms": [{"room_id": "%s"}]}\n```\nGood luck!',
    'I think {"reasoning": "x", "rooms": [{"room_id": "%s", "nodes": []}]} is right.',
    '[{"room_id": "%s", "nodes": []}]',
    '{"rooms": [{"room_id": "%s", "nodes": [{"id": "nope"}]}]}',
])
def test_lenient_shapes(ix, text):
    k = room(ix, "kitchen")
    p = validate_answer(text % k.sid, ix, 3, 3)
    assert p.rooms[0].room_sid == k.sid


@pytest.mark.parametrize("text,match", [
    ("", "not JSON"),
    ("   ", "not JSON"),
    ("I don't know.", "not JSON"),
    ('{"rooms": "kitchen"}', "rooms"),
    ('{"reasoning": "no rooms key"}', "rooms"),
    ('{"rooms": []}', "empty"),
    ('{"rooms": [{"room": "r62b314"}]}', "no usable room"),
    ('{"rooms": [{"room_id": 5, "nodes": []}]}', "no usable room"),
    ('{"rooms": [{"room_id": "r62b314", "nodes": "o1"}]}', "no usable room"),
    ('42', "rooms"),
])
def test_unusable_answers(ix, text, match):
    with pytest.raises(AnswerError, match=match):
        validate_answer(text, ix, 3, 3)


def test_wrong_typed_entry_dropped_others_kept(ix):
    k = room(ix, "kitchen")
    text = json.dumps({"rooms": [{"room_id": 7}, {"room_id": k.sid, "nodes": [1, None]}, "lounge"]})
    p = validate_answer(text, ix, 3, 3)
    assert [r.room_sid for r in p.rooms] == [k.sid]
    assert sum(1 for n in p.notes if "dropped" in n) >= 2


def test_reasoning_wrong_type_ignored(ix):
    k = room(ix, "kitchen")
    p = validate_answer(json.dumps({"reasoning": ["a"], "rooms": [{"room_id": k.sid}]}), ix, 3, 3)
    assert p.reasoning == ""


def test_stage_two_restriction(ix):
    k, lo = room(ix, "kitchen"), room(ix, "lounge")
    p = validate_answer(ans((k.sid, [nodes(ix, "lounge")[0]]), (lo.sid, [])), ix, 3, 3, allowed_rooms=[k.sid])
    assert [r.room_sid for r in p.rooms] == [k.sid]


def test_response_schema_shape():
    import jsonschema
    s = response_schema(3, 2)
    jsonschema.Draft7Validator.check_schema(s)
    assert s["properties"]["rooms"]["maxItems"] == 3
    assert s["properties"]["rooms"]["items"]["properties"]["nodes"]["maxItems"] == 2
    assert "nodes" not in response_schema(3, 2, with_nodes=False)["properties"]["rooms"]["items"]["properties"]
