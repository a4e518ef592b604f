"""The LLM backend against FakeOpenAIServer (a real local HTTP server speaking chat completions): scripted answers,
500s, timeouts, garbage, fenced JSON, hallucinated ids, limits; retry, offline fallback, two-stage / auto modes,
response cache; the API key never reaches the logs."""
import json
import logging
import os

import pytest

from osmag_llm.map import load_map
from osmag_llm.llm.openai_chat import ChatConfig
from osmag_llm.retrieval import RetrievalConfig, Retriever
from osmag_llm.retrieval.embedder import check_model_dir, default_model_dir, runtime_missing, ModelDirError
from osmag_llm.retrieval.mapindex import MapIndex
from osmag_llm.retrieval.result import BACKEND_ERROR, SUCCESS
from osmag_llm.testing.fake_openai import FakeOpenAIServer

pytest.importorskip("openai", reason="the 'openai' package (<2.3) is not installed (tools/python_requirements.txt)")

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEMO = os.path.join(REPO, "maps", "demo_building.osm")
SECRET = "sk-retrieval-SECRET-9f8e7d6c5b4a"


@pytest.fixture(scope="module")
def demo():
    return load_map(DEMO)


@pytest.fixture(scope="module")
def ix(demo):
    return MapIndex(demo)


@pytest.fixture
def model_dir():
    d = default_model_dir()
    miss = runtime_missing()
    if miss:
        pytest.skip("offline retriever needs the Python package '%s' (tools/python_requirements.txt)" % miss)
    try:
        check_model_dir(d)
    except ModelDirError as e:
        pytest.skip("offline model dir absent: %s" % e)
    return d


@pytest.fixture(autouse=True)
def key(monkeypatch):
    monkeypatch.setenv("OSMAG_TEST_RETRIEVAL_KEY", SECRET)


def make(demo, srv, tmp_path, model_dir="", timeout_s=1.0, **kw):
    chat = ChatConfig(base_url=srv.base_url, model="fake-llm", api_key_env="OSMAG_TEST_RETRIEVAL_KEY",
                      timeout_s=timeout_s, max_retries=1, retry_backoff_s=0.01)
    cfg = dict(backend="openai", mode="one_stage", chat=chat, cache_dir=str(tmp_path / "cache"),
               model_dir=model_dir or str(tmp_path / "no-model"))
    cfg.update(kw)
    return Retriever(demo, RetrievalConfig(**cfg))


def room(ix, name):
    return [a for a in ix.rooms if a.name == name][0]


def answer(ix, *pairs, reasoning="coffee machines are in kitchens"):
    rooms = []
    for name, k in pairs:
        a = room(ix, name)
        rooms.append({"room_id": a.sid, "nodes": [s.sid for s in ix.nodes_in(a)][:k]})
    return json.dumps({"reasoning": reasoning, "rooms": rooms})


def test_one_stage_success_and_request(demo, ix, tmp_path):
    good = answer(ix, ("kitchen", 2), ("pantry", 1))
    with FakeOpenAIServer([{"content": good, "usage": {"prompt_tokens": 3000, "completion_tokens": 40,
                                                       "total_tokens": 3040}}]) as srv:
        r = make(demo, srv, tmp_path).retrieve("coffee machine")
        assert r.outcome == SUCCESS, r.message
        assert r.backend == "openai:fake-llm" and r.mode == "one_stage" and not r.fallback_used
        assert r.room_names() == ["kitchen", "pantry"] and len(r.nodes) == 3
        assert (r.tokens_in, r.tokens_out) == (3000, 40)
        assert r.reasoning == "coffee machines are in kitchens"
        assert r.prompt_tokens_estimated and r.prompt_tokens_estimated > 1000
        req = srv.chat_requests[0]
        assert req["model"] == "fake-llm" and req["temperature"] == 0.0
        assert req["messages"][0]["role"] == "system" and "semantic-osmAG" in req["messages"][0]["content"]
        user = req["messages"][1]["content"]
        assert "Query: coffee machine" in user and room(ix, "lounge").sid in user
        assert req["response_format"]["type"] == "json_schema"


def test_markdown_fenced_answer(demo, ix, tmp_path):
    with FakeOpenAIServer([{"content": "Sure!\n```json\n%s\n```" % answer(ix, ("lounge", 1))}]) as srv:
        r = make(demo, srv, tmp_path).retrieve("sofa")
        assert r.outcome == SUCCESS and r.room_names() == ["lounge"]


def test_limits_enforced(demo, ix, tmp_path):
    many = answer(ix, ("kitchen", 6), ("lounge", 5), ("lobby", 4), ("library", 3), ("pantry", 2))
    with FakeOpenAIServer([{"content": many}]) as srv:
        r = make(demo, srv, tmp_path).retrieve("chair")
        assert r.room_names() == ["kitchen", "lounge", "lobby"]
        per_room = {}
        for n in r.nodes:
            per_room[n.room_name] = per_room.get(n.room_name, 0) + 1
        assert max(per_room.values()) == 3 and len(r.nodes) == 9
        assert "cut to 3 rooms" in r.message
        r2 = make(demo, srv, tmp_path, response_cache=False).retrieve("chair", max_rooms=2, max_nodes=1)
        assert len(r2.nodes) == 2


def test_hallucinated_ids_then_retry_succeeds(demo, ix, tmp_path):
    bad = json.dumps({"reasoning": "x", "rooms": [{"room_id": "r999999", "nodes": ["o777777"]}]})
    with FakeOpenAIServer([{"content": bad}, {"content": answer(ix, ("kitchen", 1))}]) as srv:
        r = make(demo, srv, tmp_path).retrieve("fridge")
        assert r.outcome == SUCCESS and not r.fallback_used and r.room_names() == ["kitchen"]
        assert len(srv.chat_requests) == 2
        retry = srv.chat_requests[1]["messages"]
        assert retry[-2]["role"] == "assistant" and retry[-2]["content"] == bad
        assert retry[-1]["role"] == "user" and "r999999" in retry[-1]["content"]
        assert "first answer unusable" in r.message
        assert r.tokens_in > 0 and r.tokens_out > 0


def test_hallucinated_node_in_real_room_is_dropped(demo, ix, tmp_path):
    k = room(ix, "kitchen")
    text = json.dumps({"rooms": [{"room_id": k.sid, "nodes": ["o123abc", ix.nodes_in(k)[0].sid]}]})
    with FakeOpenAIServer([{"content": text}]) as srv:
        r = make(demo, srv, tmp_path).retrieve("chair in the kitchen")
        assert [n.node_id for n in r.nodes] == [ix.nodes_in(k)[0].sid]
        assert "o123abc" in r.message


def test_garbage_twice_falls_back_to_offline(demo, tmp_path, model_dir):
    with FakeOpenAIServer([{"content": "I am not sure, maybe the kitchen?"}]) as srv:
        r = make(demo, srv, tmp_path, model_dir=model_dir).retrieve("coffee machine")
        assert len(srv.chat_requests) == 2
        assert r.fallback_used and r.outcome == SUCCESS and r.backend == "offline"
        assert "offline" in r.message and "not JSON" in r.message
        assert r.room_names()[0] == "kitchen"
        assert r.tokens_in > 0


@pytest.mark.parametrize("reply", [
    {"status": 500},
    {"status": 503, "error": "overloaded"},
    {"raw_body": b"\x00garbage\xff"},
    {"content": "slow", "delay_s": 1.0},
])
def test_transport_failures_fall_back(demo, tmp_path, model_dir, reply):
    with FakeOpenAIServer([reply]) as srv:
        r = make(demo, srv, tmp_path, model_dir=model_dir, timeout_s=0.3).retrieve("sofa")
        assert r.fallback_used and r.outcome == SUCCESS and r.room_names()[0] == "lounge"
        assert "answered by the offline retriever" in r.message


def test_500_then_success_is_no_fallback(demo, ix, tmp_path):
    with FakeOpenAIServer([{"status": 500}, {"content": answer(ix, ("lounge", 1))}]) as srv:
        r = make(demo, srv, tmp_path).retrieve("sofa")
        assert r.outcome == SUCCESS and not r.fallback_used and len(srv.chat_requests) == 2


def test_no_fallback_gives_backend_error(demo, tmp_path):
    with FakeOpenAIServer([{"status": 500}]) as srv:
        r = make(demo, srv, tmp_path, fallback=False).retrieve("sofa")
        assert r.outcome == BACKEND_ERROR and not r.nodes and "500" in r.message


def test_fallback_without_model_dir_gives_backend_error(demo, tmp_path):
    with FakeOpenAIServer([{"status": 500}]) as srv:
        r = make(demo, srv, tmp_path, model_dir=str(tmp_path / "missing")).retrieve("sofa")
        assert r.outcome == BACKEND_ERROR and "missing" in r.message and "500" in r.message


def test_two_stage(demo, ix, tmp_path):
    k, lo = room(ix, "kitchen"), room(ix, "lounge")
    stage1 = json.dumps({"reasoning": "food", "rooms": [{"room_id": k.sid}, {"room_id": lo.sid}]})
    stage2 = answer(ix, ("kitchen", 2))

    def script(req):
        return {"content": stage1 if "Rooms:" in req["messages"][1]["content"] else stage2}
    with FakeOpenAIServer(script) as srv:
        r = make(demo, srv, tmp_path, mode="two_stage").retrieve("mug")
        assert r.outcome == SUCCESS and r.mode == "two_stage"
        assert r.room_names() == ["kitchen", "lounge"]       # stage-1 room kept without nodes
        assert r.nodes[-1].kind == "room"
        first, second = srv.chat_requests
        assert "view:" not in first["messages"][1]["content"]            # rooms only
        assert "nodes" not in json.dumps(first["response_format"]["json_schema"]["schema"]["properties"]["rooms"])
        detail = second["messages"][1]["content"]
        assert ix.nodes_in(k)[0].sid in detail and ix.nodes_in(lo)[0].sid in detail
        assert room(ix, "library").sid not in detail
        assert r.tokens_in == 2 * 10  # the fake server's usage per call


def test_auto_mode_uses_budget(demo, ix, tmp_path):
    with FakeOpenAIServer([{"content": answer(ix, ("kitchen", 1))}]) as srv:
        r = make(demo, srv, tmp_path, mode="auto", token_budget=100000).retrieve("kettle")
        assert r.mode == "one_stage" and len(srv.chat_requests) == 1
    k = room(ix, "kitchen")
    with FakeOpenAIServer([{"content": json.dumps({"rooms": [{"room_id": k.sid}]})},
                           {"content": answer(ix, ("kitchen", 1))}]) as srv:
        r = make(demo, srv, tmp_path, mode="auto", token_budget=500).retrieve("kettle")
        assert r.mode == "two_stage" and len(srv.chat_requests) == 2
    with FakeOpenAIServer([{"content": answer(ix, ("kitchen", 1))}]) as srv:   # request mode overrides the param
        r = make(demo, srv, tmp_path, mode="two_stage", response_cache=False).retrieve("kettle", mode="one_stage")
        assert r.mode == "one_stage"


def test_response_cache(demo, ix, tmp_path):
    with FakeOpenAIServer([{"content": answer(ix, ("kitchen", 1))}]) as srv:
        rt = make(demo, srv, tmp_path)
        a = rt.retrieve("kettle")
        b = rt.retrieve("  KETTLE ")
        assert len(srv.chat_requests) == 1
        assert b.cached and not a.cached and b.tokens_in == 0 and [n.node_id for n in a.nodes] == \
            [n.node_id for n in b.nodes]
        c = make(demo, srv, tmp_path).retrieve("kettle")           # a new process: the on-disk cache
        assert c.cached and len(srv.chat_requests) == 1
        rt.retrieve("kettle", mode="two_stage")                     # another mode is another key
        assert len(srv.chat_requests) > 1


def test_fallback_answers_are_not_cached(demo, ix, tmp_path, model_dir):
    with FakeOpenAIServer([{"status": 500}, {"status": 500}, {"content": answer(ix, ("lounge", 1))}]) as srv:
        rt = make(demo, srv, tmp_path, model_dir=model_dir)
        assert rt.retrieve("sofa").fallback_used
        r = rt.retrieve("sofa")
        assert not r.fallback_used and not r.cached


def test_api_key_never_logged(demo, ix, tmp_path, caplog, model_dir):
    caplog.set_level(logging.DEBUG)
    for name in ("openai", "httpx", "httpcore", "osmag_llm"):
        logging.getLogger(name).setLevel(logging.DEBUG)
    script = [{"status": 500}, {"content": "garbage"}, {"content": "garbage"},
              {"status": 401, "error": "invalid key " + SECRET}, {"content": answer(ix, ("kitchen", 1))}]
    with FakeOpenAIServer(script) as srv:
        rt = make(demo, srv, tmp_path, model_dir=model_dir, response_cache=False)
        results = [rt.retrieve("kettle"), rt.retrieve("fridge"), rt.retrieve("sink")]
        hdr = {k.lower(): v for k, v in srv.requests[0]["headers"].items()}
        assert hdr["authorization"] == "Bearer " + SECRET     # it was really sent ...
    assert any(r.fallback_used for r in results)
    everything = caplog.text + "".join(json.dumps(r.to_dict()) for r in results) + repr(rt.cfg)
    assert len(caplog.records) > 5
    assert SECRET not in everything                              # ... and never logged or returned
