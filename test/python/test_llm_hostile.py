"""The chat client against hostile servers (issue #13): bounded time, bounded size, linear parsing, no key leak.

Before (3ba84ba): a server dripping a byte per second kept a request alive for as long as it dripped (85 s with a 3 s
timeout); a gzip bomb inflated in memory (2.5 GB RSS); extract_json on 1 MB of '{' took 33 s (10 MB never ended)
and '[' * 100000 raised RecursionError; a key echoed in a 200 answer was returned unredacted; there was no key file.
"""
import logging
import os
import time

import pytest

from osmag_llm.llm import ChatBadResponse, ChatConfig, ChatError, ChatTimeout, NotJSON, OpenAIChat, extract_json
from osmag_llm.testing.fake_openai import FakeOpenAIServer
from osmag_llm.testing.hostile_llm import HostileLLMServer

pytest.importorskip("openai", reason="the 'openai' package (<2.3) is not installed")

SECRET = "sk-hostile-SENTINEL-0123456789"
MSG = [{"role": "user", "content": "where is the cup?"}]


@pytest.fixture
def key_env(monkeypatch):
    monkeypatch.setenv("OSMAG_TEST_KEY", SECRET)
    return SECRET


def _chat(srv, **kw):
    cfg = dict(base_url=srv.base_url, model="m", api_key_env="OSMAG_TEST_KEY", timeout_s=1.0, max_retries=0,
               retry_backoff_s=0.01)
    cfg.update(kw)
    return OpenAIChat(ChatConfig(**cfg))


def test_drip_cannot_stretch_the_timeout(key_env):
    with HostileLLMServer("drip", interval_s=0.05) as srv:     # ~300 bytes of reply: 15 s at this pace
        t = time.monotonic()
        with pytest.raises(ChatTimeout):
            _chat(srv).complete(MSG)
        assert time.monotonic() - t < 2.0
        t = time.monotonic()
        with pytest.raises(ChatTimeout):                           # a deadline cuts the attempt shorter still
            _chat(srv, timeout_s=5.0).complete(MSG, deadline=time.monotonic() + 0.5)
        assert time.monotonic() - t < 1.5


def test_hang_is_a_timeout(key_env):
    with HostileLLMServer("hang") as srv:
        t = time.monotonic()
        with pytest.raises(ChatTimeout):
            _chat(srv, max_retries=1).complete(MSG)
        assert time.monotonic() - t < 3.5


@pytest.mark.parametrize("mode", ["huge", "gzip_bomb"])
def test_oversized_bodies_are_refused(key_env, mode):
    with HostileLLMServer(mode, size=64 * 1024 * 1024) as srv:
        t = time.monotonic()
        with pytest.raises(ChatBadResponse) as ei:
            _chat(srv, max_response_bytes=1024 * 1024, max_retries=2).complete(MSG)
        assert "max_response_bytes" in str(ei.value)
        assert srv.requests == 1                                   # not retried
        assert time.monotonic() - t < 3.0


def test_gzip_reply_under_the_limit_is_read(key_env):
    with HostileLLMServer("gzip_ok") as srv:
        assert _chat(srv).complete(MSG).text == '{"a": 1}'


def test_key_echo_is_redacted_everywhere(key_env, caplog):
    caplog.set_level(logging.DEBUG)
    with HostileLLMServer("key_echo") as srv:
        r = _chat(srv).complete(MSG)
    assert SECRET not in r.text and "[REDACTED]" in r.text
    assert SECRET not in r.model and SECRET not in repr(r.raw)
    assert SECRET not in caplog.text


@pytest.mark.parametrize("text", ["{" * 10000000, "{" * 1000000, "[" * 1000000, "{ " * 400000, "x[1," * 200000,
                                  "<think>" * 100000])
def test_extract_json_is_fast_on_floods(text):
    t = time.monotonic()
    with pytest.raises(NotJSON):
        extract_json(text)
    assert time.monotonic() - t < 1.5


def test_extract_json_deep_nesting_is_not_a_crash():
    with pytest.raises(NotJSON):
        extract_json("[" * 100000 + "]" * 100000)     # deeper than the decoder's recursion limit
    assert extract_json("noise {{ " + '{"rooms": [1]}' + " tail") == {"rooms": [1]}
    assert extract_json('{"a": {"b": [1, 2]}}') == {"a": {"b": [1, 2]}}


# ---------------------------------------------------------------------------------------------------- key file
def test_key_file_is_used_and_checked(tmp_path, monkeypatch):
    monkeypatch.setenv("OSMAG_TEST_KEY", "sk-from-env-000000")
    kf = tmp_path / "key"
    kf.write_text(SECRET + "\n")
    os.chmod(str(kf), 0o600)
    with FakeOpenAIServer([{"content": "hi"}]) as srv:
        _chat(srv, api_key_file=str(kf)).complete(MSG)
        hdr = {k.lower(): v for k, v in srv.requests[0]["headers"].items()}
        assert hdr["authorization"] == "Bearer " + SECRET          # the file wins over the variable
        os.chmod(str(kf), 0o640)
        with pytest.raises(ChatError) as ei:
            _chat(srv, api_key_file=str(kf)).complete(MSG)
        assert "readable by group or others" in str(ei.value) and SECRET not in str(ei.value)
        _chat(srv, api_key_file=str(tmp_path / "absent")).complete(MSG)     # no file: the variable still works
        hdr = {k.lower(): v for k, v in srv.requests[-1]["headers"].items()}
        assert hdr["authorization"] == "Bearer sk-from-env-000000"
