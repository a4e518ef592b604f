"""Query parsing: object text, floor/level phrases, room phrase candidates, bad queries (no model needed)."""
import pytest

from osmag_llm.retrieval.query import BadQuery, accept_room, parse_query


@pytest.mark.parametrize("q,obj", [
    ("coffee machine", "coffee machine"),
    ("where is the 3D printer?", "3D printer"),
    ("find the robot arm", "robot arm"),
    ("Where can I find a screwdriver?", "screwdriver"),
    ("I need a screwdriver", "screwdriver"),
    ("please find me the TV remote control", "TV remote control"),
    ("I'm looking for my keys.", "keys"),
])
def test_object_text(q, obj):
    assert parse_query(q).object == obj


@pytest.mark.parametrize("q,level,obj", [
    ("pillow on floor 0", "0", "pillow"),
    ("printer on level 2", "2", "printer"),
    ("monitor on the 2nd floor", "2", "monitor"),
    ("monitor on the second floor", "2", "monitor"),
    ("toilet on the ground floor", "0", "toilet"),
    ("bike in the basement", "basement", "bike"),
    ("mug on level -1", "-1", "mug"),
    ("stapler 2F", "2", "stapler"),
    ("stapler on F3", "3", "stapler"),
    ("car B1", "-1", "car"),
    ("sofa on floor 1.5", "1.5", "sofa"),
    ("sofa", None, "sofa"),
])
def test_level_phrases(q, level, obj):
    p = parse_query(q)
    assert p.level_text == level
    assert p.object == obj


def test_room_phrase_candidates_and_accept():
    p = parse_query("pillow in the living room on floor 0")
    assert p.level_text == "0"
    assert p.candidates == [(7, "living room")]
    accept_room(p, *p.candidates[0])
    assert p.object == "pillow" and p.room_phrase == "living room"
    p = parse_query("pen in the drawer in the office")
    assert [c[1] for c in p.candidates] == ["drawer in the office", "office"]
    accept_room(p, *p.candidates[1])
    assert p.object == "pen in the drawer"


def test_room_name_with_floor_prefix():
    p = parse_query("sink in the 1F restroom")
    assert p.level_text == "1" and p.candidates[0][1] == "restroom"


def test_unaccepted_preposition_stays_in_object():
    p = parse_query("I need to heat my lunch in a microwave")
    assert "microwave" in p.object


@pytest.mark.parametrize("q", ["", "   ", "\x00", "?!", None, 42, "x" * 501,
                               "mug \ud800", b"mug \xff".decode("utf-8", "surrogateescape")])   # not UTF-8
def test_bad_queries(q):
    with pytest.raises(BadQuery):
        parse_query(q)
