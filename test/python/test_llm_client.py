"""osmag_llm.llm: the OpenAI-compatible chat client against FakeOpenAIServer (a real local HTTP server)."""
import base64
import json
import logging

import pytest

from osmag_llm.llm import (ChatBadResponse, ChatConfig, ChatError, ChatHTTPError, ChatTimeout, OpenAIChat,
                           extract_json, image_content_part, NotJSON)
from osmag_llm.llm.images import encode_png_rgb
from osmag_llm.testing.fake_openai import FakeOpenAIServer

openai = pytest.importorskip("openai", reason="the 'openai' package (<2.3) is not installed: see "
                                              "tools/python_requirements.txt")

SECRET = "sk-test-SECRET-0123456789abcdef"
SCHEMA = {"type": "object", "properties": {"a": {"type": "integer"}}, "required": ["a"]}


def _cfg(srv, **kw):
    base = dict(base_url=srv.base_url, model="fake-model", api_key_env="OSMAG_TEST_KEY", timeout_s=2.0,
                max_retries=2, retry_backoff_s=0.01)
    base.update(kw)
    return ChatConfig(**base)


@pytest.fixture
def key_env(monkeypatch):
    monkeypatch.setenv("OSMAG_TEST_KEY", SECRET)
    return SECRET


def test_plain_reply_and_request_shape(key_env):
    with FakeOpenAIServer([{"content": '{"a": 1}', "usage": {"prompt_tokens": 42, "completion_tokens": 7,
                                                               "total_tokens": 49}}]) as srv:
        chat = OpenAIChat(_cfg(srv, temperature=0.0))
        r = chat.complete([{"role": "system", "content": "s"}, {"role": "user", "content": "u"}],
                          json_schema=SCHEMA, max_tokens=64)
        assert r.text == '{"a": 1}'
        assert (r.tokens_in, r.tokens_out) == (42, 7)
        assert r.latency_s >= 0 and r.model == "fake-model"
        assert r.response_format == "json_schema"
        req = srv.chat_requests[0]
        assert req["model"] == "fake-model" and req["temperature"] == 0.0 and req["max_tokens"] == 64
        assert req["messages"][1] == {"role": "user", "content": "u"}
        assert req["response_format"]["type"] == "json_schema"
        assert req["response_format"]["json_schema"]["schema"] == SCHEMA
        hdr = {k.lower(): v for k, v in srv.requests[0]["headers"].items()}
        assert hdr["authorization"] == "Bearer " + SECRET


def test_missing_key_uses_dummy(monkeypatch):
    monkeypatch.delenv("OSMAG_TEST_KEY", raising=False)
    with FakeOpenAIServer([{"content": "hi"}]) as srv:
        OpenAIChat(_cfg(srv)).complete([{"role": "user", "content": "x"}])
        hdr = {k.lower(): v for k, v in srv.requests[0]["headers"].items()}
        assert hdr["authorization"] == "Bearer EMPTY"


def test_json_object_without_schema_and_text_mode(key_env):
    with FakeOpenAIServer([{"content": "{}"}]) as srv:
        OpenAIChat(_cfg(srv)).complete([{"role": "user", "content": "x"}])
        assert srv.chat_requests[-1]["response_format"] == {"type": "json_object"}
        OpenAIChat(_cfg(srv, response_format="text")).complete([{"role": "user", "content": "x"}], json_schema=SCHEMA)
        assert "response_format" not in srv.chat_requests[-1]


def test_downgrade_on_400_and_remembered(key_env):
    with FakeOpenAIServer([{"content": '{"a": 2}', "reject_response_format": True}]) as srv:
        chat = OpenAIChat(_cfg(srv))
        r = chat.complete([{"role": "user", "content": "x"}], json_schema=SCHEMA)
        assert r.text == '{"a": 2}' and r.response_format == "text"
        kinds = [(q.get("response_format") or {}).get("type") for q in srv.chat_requests]
        assert kinds == ["json_schema", "json_object", None]
        chat.complete([{"role": "user", "content": "x"}], json_schema=SCHEMA)
        assert "response_format" not in srv.chat_requests[-1]  # remembered: no second probe


def test_downgrade_json_schema_to_json_object():
    def script(req):
        if (req.get("response_format") or {}).get("type") == "json_schema":
            return {"status": 400, "error": "unknown response_format type"}
        return {"content": '{"a": 3}'}
    with FakeOpenAIServer(script) as srv:
        r = OpenAIChat(_cfg(srv)).complete([{"role": "user", "content": "x"}], json_schema=SCHEMA)
        assert r.response_format == "json_object"


def test_retries_on_500_then_success(key_env):
    with FakeOpenAIServer([{"status": 500}, {"status": 503}, {"content": "ok"}]) as srv:
        r = OpenAIChat(_cfg(srv)).complete([{"role": "user", "content": "x"}])
        assert r.text == "ok" and r.attempts == 3 and len(srv.chat_requests) == 3


def test_500_exhausts_retries(key_env):
    with FakeOpenAIServer([{"status": 500}]) as srv:
        with pytest.raises(ChatHTTPError) as ei:
            OpenAIChat(_cfg(srv, max_retries=1)).complete([{"role": "user", "content": "x"}])
        assert ei.value.status == 500 and len(srv.chat_requests) == 2
        assert "500" in str(ei.value)


def test_404_not_retried(key_env):
    with FakeOpenAIServer([{"status": 404, "error": "model not found"}]) as srv:
        with pytest.raises(ChatHTTPError) as ei:
            OpenAIChat(_cfg(srv)).complete([{"role": "user", "content": "x"}])
        assert ei.value.status == 404 and len(srv.chat_requests) == 1


def test_401_names_env_var_not_key(key_env):
    with FakeOpenAIServer([{"status": 401, "error": "bad key " + SECRET}]) as srv:
        with pytest.raises(ChatHTTPError) as ei:
            OpenAIChat(_cfg(srv)).complete([{"role": "user", "content": "x"}])
        assert "OSMAG_TEST_KEY" in str(ei.value) and SECRET not in str(ei.value)


def test_timeout_retried_then_raises(key_env):
    with FakeOpenAIServer([{"content": "late", "delay_s": 1.0}]) as srv:
        with pytest.raises(ChatTimeout):
            OpenAIChat(_cfg(srv, timeout_s=0.2, max_retries=1)).complete([{"role": "user", "content": "x"}])
        assert len(srv.chat_requests) == 2


def test_timeout_then_success(key_env):
    with FakeOpenAIServer([{"content": "late", "delay_s": 1.0}, {"content": "fast"}]) as srv:
        r = OpenAIChat(_cfg(srv, timeout_s=0.3)).complete([{"role": "user", "content": "x"}])
        assert r.text == "fast"


@pytest.mark.parametrize("reply", [
    {"raw_body": b"\x00\xffgarbage{{"},
    {"raw_body": b"<html>oops</html>", "content_type": "text/html"},
    {"raw_body": json.dumps({"choices": []})},
    {"raw_body": json.dumps({"choices": [{"index": 0, "message": {"role": "assistant", "content": None}}]})},
    {"raw_body": json.dumps({"object": "nothing"})},
])
def test_garbage_is_bad_response(key_env, reply):
    with FakeOpenAIServer([reply]) as srv:
        with pytest.raises(ChatBadResponse):
            OpenAIChat(_cfg(srv)).complete([{"role": "user", "content": "x"}])


def test_unreachable_server(key_env):
    with FakeOpenAIServer() as srv:
        url = srv.base_url
    with pytest.raises(ChatHTTPError) as ei:
        OpenAIChat(ChatConfig(base_url=url, model="m", api_key_env="OSMAG_TEST_KEY", timeout_s=1.0, max_retries=0)
                   ).complete([{"role": "user", "content": "x"}])
    assert ei.value.status == 0 and "cannot reach" in str(ei.value)


def test_key_never_in_logs_or_reprs(key_env, caplog):
    caplog.set_level(logging.DEBUG)
    for name in ("openai", "httpx", "httpcore", "osmag_llm"):
        logging.getLogger(name).setLevel(logging.DEBUG)
    rej = {"reject_response_format": True, "content": "x"}
    with FakeOpenAIServer([{"status": 500}, rej, rej, rej, {"status": 401, "error": "echo " + SECRET}]) as srv:
        chat = OpenAIChat(_cfg(srv))
        chat.complete([{"role": "user", "content": "x"}], json_schema=SCHEMA)
        with pytest.raises(ChatError) as ei:
            chat.complete([{"role": "user", "content": "x"}])
        assert ei.value.__cause__ is None and ei.value.__suppress_context__
        text = caplog.text + repr(chat) + repr(chat.cfg) + str(ei.value)
        assert caplog.records, "expected some log records"
        assert SECRET not in text


def test_config_validation():
    with pytest.raises(ValueError, match="response_format"):
        ChatConfig(response_format="yaml")
    with pytest.raises(ValueError, match="bogus"):
        ChatConfig.from_dict({"bogus": 1})
    c = ChatConfig.from_dict({"model": "m", "timeout_s": "5", "max_retries": "1"})
    assert c.timeout_s == 5.0 and c.max_retries == 1


def test_missing_openai_package(monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "openai", None)
    with pytest.raises(ChatError, match="'openai'"):
        OpenAIChat(ChatConfig(base_url="http://127.0.0.1:9/v1", model="m")).complete([{"role": "user",
                                                                                         "content": "x"}])


def test_image_content_part():
    np = pytest.importorskip("numpy")
    img = np.zeros((8, 10, 3), dtype=np.uint8)
    img[:, :, 2] = 255  # red in BGR
    p = image_content_part(img)
    assert p["type"] == "image_url" and p["image_url"]["url"].startswith("data:image/")
    p2 = image_content_part(b"\xff\xd8\xff", mime="image/jpeg")
    assert p2["image_url"]["url"] == "data:image/jpeg;base64," + base64.b64encode(b"\xff\xd8\xff").decode()
    png = encode_png_rgb(img[:, :, ::-1].copy())
    assert png.startswith(b"\x89PNG")
    with pytest.raises(ValueError):
        image_content_part(b"")
    with pytest.raises(ValueError):
        image_content_part(img, mime="image/gif")


def test_image_in_request(key_env):
    with FakeOpenAIServer([{"content": "yes"}]) as srv:
        part = image_content_part(b"JPEGDATA", mime="image/jpeg")
        OpenAIChat(_cfg(srv)).complete([{"role": "user", "content": [{"type": "text", "text": "cup?"}, part]}])
        content = srv.chat_requests[0]["messages"][0]["content"]
        assert content[1]["image_url"]["url"].startswith("data:image/jpeg;base64,")


def test_models_endpoint(key_env):
    with FakeOpenAIServer(models=["a", "b"]) as srv:
        assert OpenAIChat(_cfg(srv)).list_models() == ["a", "b"]


@pytest.mark.parametrize("text,expected", [
    ('{"a": 1}', {"a": 1}),
    ('```json\n{"a": 1}\n```', {"a": 1}),
    ('Sure! Here it is:\n```\n{"a": [1, 2]}\n```\nBye', {"a": [1, 2]}),
    ('The answer is {"a": 1} as requested.', {"a": 1}),
    ('<think>hmm {"no": 0}</think>{"a": 5}', {"a": 5}),
])
def test_extract_json(text, expected):
    assert extract_json(text) == expected


@pytest.mark.parametrize("text", ["", "   ", "no json here", "{broken", None])
def test_extract_json_fails(text):
    with pytest.raises(NotJSON):
        extract_json(text)
