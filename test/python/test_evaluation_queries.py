"""osmag_llm.evaluation.queries: the query-file format and its error messages (file, entry, field)."""
import json

import pytest

from conftest import DEMO_MAP, REPO
from osmag_llm.evaluation.queries import KINDS, QueryFileError, check_against_map, load_queries, parse_queries
from osmag_llm.map import load_map

DEMO_Q = REPO + "/maps/demo_building_queries.json"
GOOD = {"query": "kettle", "kind": "static", "object": "kettle", "rooms": ["kitchen"]}


def _write(tmp_path, data, name="q.json"):
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else json.dumps(data), encoding="utf-8")
    return str(p)


def test_demo_query_file_loads_and_matches_the_map():
    qs = load_queries(DEMO_Q)
    assert len(qs) == 79
    counts = {k: sum(1 for q in qs if q.kind == k) for k in KINDS}
    assert counts == {"static": 33, "constrained": 18, "viewpoint_only": 15, "unmapped": 13,   # maps/demo_building.md
                      "relocated": 0}
    assert all(q.level is None for q in qs if q.kind != "constrained")
    check_against_map(qs, load_map(DEMO_MAP), DEMO_Q)
    assert qs[0].to_dict() == json.load(open(DEMO_Q, encoding="utf-8"))[0]


def test_level_normalised_to_string():
    q = parse_queries([dict(GOOD, kind="constrained", level=2)])[0]
    assert q.level == "2"
    assert parse_queries([dict(GOOD, level=" 1 ")])[0].level == "1"


@pytest.mark.parametrize("entry,needle", [
    ({"kind": "static", "object": "x", "rooms": ["a"]}, "entry 0: field 'query': missing"),
    (dict(GOOD, query="  "), "field 'query': must be a non-empty string"),
    (dict(GOOD, kind="moved"), "field 'kind': 'moved' is not one of static, constrained, viewpoint_only, unmapped, relocated"),
    (dict(GOOD, object=3), "entry 0 ('kettle'): field 'object': must be a non-empty string"),
    (dict(GOOD, rooms="kitchen"), "field 'rooms': must be a non-empty list"),
    (dict(GOOD, rooms=[]), "field 'rooms': must be a non-empty list"),
    (dict(GOOD, rooms=["kitchen", ""]), "field 'rooms': every room must be a non-empty string"),
    (dict(GOOD, rooms=["kitchen", "kitchen"]), "field 'rooms': repeated room name"),
    (dict(GOOD, query="mug \ud800"), "field 'query': 'mug \\ud800' holds '\\ud800', not a character"),
    (dict(GOOD, rooms=[{"name": "k\udcff", "level": "1"}]), "field 'rooms': 'k\\udcff' holds"),
    (dict(GOOD, level=["1"]), "field 'level': must be a string"),
    (dict(GOOD, level=True), "field 'level': must be a string"),
    (dict(GOOD, level=""), "field 'level': empty"),
    ({"query": "kettle", "kind": "static", "object": "kettle", "room": ["kitchen"]}, "field 'room': unknown field"),
])
def test_entry_errors_name_file_entry_field(tmp_path, entry, needle):
    path = _write(tmp_path, [GOOD, GOOD, entry])
    with pytest.raises(QueryFileError) as ei:
        load_queries(path)
    msg = str(ei.value)
    assert msg.startswith(path + ": entry 2"), msg
    assert needle.replace("entry 0", "entry 2") in msg, msg


def test_file_level_errors(tmp_path):
    with pytest.raises(QueryFileError, match="cannot read"):
        load_queries(str(tmp_path / "missing.json"))
    with pytest.raises(QueryFileError, match=r"q\.json: not valid JSON"):
        load_queries(_write(tmp_path, "[{"))
    with pytest.raises(QueryFileError, match="expected a JSON list of query entries, got dict"):
        load_queries(_write(tmp_path, {"queries": []}))
    with pytest.raises(QueryFileError, match="no queries"):
        load_queries(_write(tmp_path, []))
    with pytest.raises(QueryFileError, match="entry 1: expected an object, got str"):
        load_queries(_write(tmp_path, [GOOD, "kettle"]))
    assert issubclass(QueryFileError, ValueError)    # the CLI turns it into one error line


def test_check_against_map():
    m = load_map(DEMO_MAP)
    with pytest.raises(QueryFileError, match=r"x\.json: entry 0 \('kettle'\): field 'rooms': 'kichen' is not an area"):
        check_against_map(parse_queries([dict(GOOD, rooms=["kichen"])]), m, "x.json")
    with pytest.raises(QueryFileError, match=r"field 'level': '7' is not a level of the map \(1, 2\)"):
        check_against_map(parse_queries([dict(GOOD, level="7")]), m, "x.json")
