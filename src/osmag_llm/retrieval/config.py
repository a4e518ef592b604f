"""Retrieval configuration (``config/retrieval.yaml``, the ROS node's private params, the CLI's ``--config``).

Every key is documented in docs/retrieval.md; unknown keys and bad values raise :class:`ConfigError` naming the key.
"""
import os
from dataclasses import dataclass, field, fields
from typing import Any, Dict, Optional

from ..llm.openai_chat import ChatConfig
from .backends.offline_embedding import OfflineParams
from .result import MODES

BACKENDS = ("offline", "openai")


class ConfigError(ValueError):
    """A bad retrieval setting; the message names the key."""


@dataclass
class RetrievalConfig:
    backend: str = "offline"            # offline | openai
    mode: str = "auto"                  # one_stage | two_stage | auto (LLM backends)
    token_budget: int = 6000            # auto: two-stage when the one-stage prompt has more tokens
    max_rooms: int = 3
    max_nodes_per_room: int = 3
    prompt_dir: str = ""                # "" = the package's config/prompts
    model_dir: str = ""                 # "" = $OSMAG_MODEL_DIR or .ws/models/all-MiniLM-L6-v2
    cache_dir: str = ""                 # "" = $OSMAG_CACHE_DIR or ~/.cache/osmag_llm; "none" = memory only
    response_cache: bool = True
    fallback: bool = True               # offline fallback when the LLM fails
    max_output_tokens: int = 600
    request_timeout_s: float = 25.0     # whole request when the caller gives none (timeout_s = 0)
    fallback_reserve_s: float = 2.0     # kept for the offline fallback within a request's timeout
    constrain_ids: bool = True          # room / node ids as enums in the response schema (constrained decoding)
    chat: ChatConfig = field(default_factory=ChatConfig)
    offline: OfflineParams = field(default_factory=OfflineParams)

    def resolved_cache_dir(self) -> Optional[str]:
        c = self.cache_dir or os.environ.get("OSMAG_CACHE_DIR", "")
        if c.lower() == "none":
            return None
        return c or os.path.join(os.path.expanduser("~"), ".cache", "osmag_llm")

    @classmethod
    def from_dict(cls, d: Optional[Dict[str, Any]]) -> "RetrievalConfig":
        d = dict(d or {})
        known = {f.name for f in fields(cls)}
        bad = sorted(k for k in d if k not in known)
        if bad:
            raise ConfigError("unknown retrieval setting(s): %s (known: %s)" % (", ".join(bad),
                                                                                 ", ".join(sorted(known))))
        kw = {}  # type: Dict[str, Any]
        for k, v in d.items():
            if k == "chat":
                if not isinstance(v, dict):
                    raise ConfigError("retrieval setting 'chat' must be a mapping, got %r" % (v,))
                try:
                    kw[k] = ChatConfig.from_dict(v)
                except (TypeError, ValueError) as e:
                    raise ConfigError("retrieval setting 'chat': %s" % e)
            elif k == "offline":
                if not isinstance(v, dict):
                    raise ConfigError("retrieval setting 'offline' must be a mapping, got %r" % (v,))
                okn = {f.name for f in fields(OfflineParams)}
                badk = sorted(x for x in v if x not in okn)
                if badk:
                    raise ConfigError("unknown offline setting(s): %s (known: %s)" % (", ".join(badk),
                                                                                      ", ".join(sorted(okn))))
                try:
                    kw[k] = OfflineParams(**{x: float(y) for x, y in v.items()})
                except (TypeError, ValueError) as e:
                    raise ConfigError("retrieval setting 'offline': %s" % e)
            elif k in ("token_budget", "max_rooms", "max_nodes_per_room", "max_output_tokens"):
                try:
                    kw[k] = int(v)
                except (TypeError, ValueError):
                    raise ConfigError("retrieval setting '%s' must be an integer, got %r" % (k, v))
            elif k in ("request_timeout_s", "fallback_reserve_s"):
                try:
                    kw[k] = float(v)
                except (TypeError, ValueError):
                    raise ConfigError("retrieval setting '%s' must be a number, got %r" % (k, v))
            elif k in ("response_cache", "fallback", "constrain_ids"):
                if isinstance(v, str):
                    if v.lower() not in ("true", "false", "1", "0", "yes", "no"):
                        raise ConfigError("retrieval setting '%s' must be true/false, got %r" % (k, v))
                    v = v.lower() in ("true", "1", "yes")
                kw[k] = bool(v)
            else:
                kw[k] = "" if v is None else str(v)
        cfg = cls(**kw)
        cfg.check()
        return cfg

    def check(self) -> None:
        if self.backend not in BACKENDS:
            raise ConfigError("retrieval setting 'backend' must be one of %s, got '%s'" % ("|".join(BACKENDS),
                                                                                         self.backend))
        if self.mode not in MODES:
            raise ConfigError("retrieval setting 'mode' must be one of %s, got '%s'" % ("|".join(MODES), self.mode))
        for k in ("max_rooms", "max_nodes_per_room"):
            v = getattr(self, k)
            if not 1 <= v <= 50:
                raise ConfigError("retrieval setting '%s' must be in 1..50, got %d" % (k, v))
        if self.token_budget < 100:
            raise ConfigError("retrieval setting 'token_budget' must be >= 100, got %d" % self.token_budget)
        if not 0.1 <= self.request_timeout_s <= 3600:
            raise ConfigError("retrieval setting 'request_timeout_s' must be in 0.1..3600, got %r"
                              % self.request_timeout_s)
        if not 0 <= self.fallback_reserve_s < self.request_timeout_s:
            raise ConfigError("retrieval setting 'fallback_reserve_s' must be >= 0 and < request_timeout_s, got %r"
                              % self.fallback_reserve_s)
        if self.max_output_tokens < 16:
            raise ConfigError("retrieval setting 'max_output_tokens' must be >= 16, got %d" % self.max_output_tokens)


def load_yaml(path: str) -> Dict[str, Any]:
    """The ``retrieval`` mapping of a YAML file (or the whole file when it has no such key)."""
    try:
        import yaml
    except ImportError:
        raise ConfigError("reading %s needs PyYAML (pip install pyyaml / apt install python3-yaml)" % path)
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.safe_load(f)
    except OSError as e:
        raise ConfigError("cannot read config %s: %s" % (path, e.strerror or e))
    except yaml.YAMLError as e:
        raise ConfigError("config %s is not valid YAML: %s" % (path, " ".join(str(e).split())[:200]))
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError("config %s must hold a mapping" % path)
    return data.get("retrieval", data) if isinstance(data.get("retrieval", data), dict) else data
