"""Retrieval settings (config/retrieval.yaml, ROS params) and the response cache."""
import os

import pytest

from osmag_llm.retrieval.cache import ResponseCache, cache_key
from osmag_llm.retrieval.config import ConfigError, RetrievalConfig, load_yaml
from osmag_llm.retrieval.result import ResponseNode, RetrievalResult

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def test_shipped_yaml_is_valid_and_matches_defaults():
    d = load_yaml(os.path.join(REPO, "config", "retrieval.yaml"))
    cfg = RetrievalConfig.from_dict(d)
    default = RetrievalConfig()
    assert cfg == default, "config/retrieval.yaml and RetrievalConfig defaults disagree"


@pytest.mark.parametrize("d,match", [
    ({"backend": "gpt"}, "backend"),
    ({"mode": "three_stage"}, "mode"),
    ({"max_rooms": 0}, "max_rooms"),
    ({"max_nodes_per_room": "many"}, "max_nodes_per_room"),
    ({"token_budget": 5}, "token_budget"),
    ({"fallback": "maybe"}, "fallback"),
    ({"colour": "red"}, "colour"),
    ({"chat": {"modle": "x"}}, "modle"),
    ({"chat": {"response_format": "xml"}}, "response_format"),
    ({"chat": "gpt-4o"}, "chat"),
    ({"offline": {"prior_weight": "heavy"}}, "offline"),
    ({"offline": {"nope": 1}}, "nope"),
])
def test_bad_settings_name_the_key(d, match):
    with pytest.raises(ConfigError, match=match):
        RetrievalConfig.from_dict(d)


def test_ros_style_values():
    cfg = RetrievalConfig.from_dict({"max_rooms": "2", "fallback": "false", "chat": {"timeout_s": "5"},
                                     "offline": {"prior_weight": 1}})
    assert cfg.max_rooms == 2 and cfg.fallback is False and cfg.chat.timeout_s == 5.0
    assert cfg.offline.prior_weight == 1.0


def test_cache_dir_resolution(monkeypatch):
    monkeypatch.delenv("OSMAG_CACHE_DIR", raising=False)
    assert RetrievalConfig(cache_dir="none").resolved_cache_dir() is None
    assert RetrievalConfig(cache_dir="/x").resolved_cache_dir() == "/x"
    monkeypatch.setenv("OSMAG_CACHE_DIR", "/y")
    assert RetrievalConfig().resolved_cache_dir() == "/y"


def test_load_yaml_errors(tmp_path):
    with pytest.raises(ConfigError, match="nope.yaml"):
        load_yaml(str(tmp_path / "nope.yaml"))
    p = tmp_path / "bad.yaml"
    p.write_text("backend: [unclosed\n")
    with pytest.raises(ConfigError, match="bad.yaml"):
        load_yaml(str(p))
    p.write_text("retrieval:\n  backend: openai\n")
    assert load_yaml(str(p)) == {"backend": "openai"}


def _result():
    return RetrievalResult(query="sofa", nodes=[ResponseNode("r1", "lounge", "1", "o1", "object", "sofa", 1.0, 2.0,
                                                             0.4, 1)], reasoning="r", backend="offline")


def test_cache_key_normalises_query_and_separates_everything_else():
    base = ("Sofa ", "hash", "offline", "v1", "one_stage", 3, 3)
    k = cache_key(*base)
    assert k == cache_key(" sofa", *base[1:])
    for i, other in ((1, "hash2"), (2, "openai:x"), (3, "v2"), (4, "two_stage"), (5, 2), (6, 1)):
        b = list(base)
        b[i] = other
        assert cache_key(*b) != k


def test_response_cache_memory_and_disk(tmp_path):
    c = ResponseCache(str(tmp_path))            # keys are hex digests (cache_key); others never reach the disk
    assert c.get("0a1b") is None
    c.put("0a1b", _result())
    got = c.get("0a1b")
    assert got.nodes[0].label == "sofa" and got.backend == "offline"
    c2 = ResponseCache(str(tmp_path))           # another process
    assert c2.get("0a1b").to_dict() == _result().to_dict()
    bad = _result()
    bad.fallback_used = True
    c.put("0f", bad)
    assert c.get("0f") is None                   # fallbacks are not cached
    open(os.path.join(str(tmp_path), "responses", "0c.json"), "w").write("{not json")
    assert c.get("0c") is None
    m = ResponseCache(None, max_entries=2)
    for key in "abc":
        m.put(key, _result())
    assert m.get("a") is None and m.get("c") is not None
