"""OpenAI-compatible chat client (OpenAI, StepFun, vLLM, Ollama, llama.cpp servers) built on the official ``openai``
package (``<2.3`` so it installs on the robot's Python 3.8).  ROS-free; shared by retrieval and detection.

    from osmag_llm.llm import ChatConfig, OpenAIChat
    chat = OpenAIChat(ChatConfig(base_url="http://localhost:8000/v1", model="Qwen2.5-7B-Instruct"))
    reply = chat.complete([{"role": "user", "content": "hi"}], json_schema={"type": "object"})
    print(reply.text, reply.tokens_in, reply.tokens_out, reply.latency_s)

Behaviour:

- The API key comes from the key file ``ChatConfig.api_key_file`` when it exists (refused when group- or
  world-readable), else from the environment variable named by ``ChatConfig.api_key_env``, at each client creation
  (:mod:`.keys`); it is never stored in the config, never logged, and redacted from every text that leaves the
  client (answer text, raw body, exception and log messages), should a server echo it.  No key at all: the dummy
  ``EMPTY`` (local servers ignore it; a server that needs one answers 401, reported as :class:`ChatHTTPError`).
- Each attempt is bounded in total time (every socket operation cut to the attempt's timeout: a server dripping a
  byte per second cannot stretch it) and in size (``max_response_bytes`` on the wire and after gzip/deflate
  decoding): :mod:`.bounded_http`.
- ``response_format``: ``json_schema`` (or ``auto``) sends the schema as OpenAI structured output when one is given;
  when the server rejects it with HTTP 400 the client downgrades to ``json_object``, then to plain text, and remembers
  the level once a downgraded request succeeded (any 400 counts as a rejection; after plain text it is raised).
  ``json_object`` starts at that level; ``text`` never sends ``response_format``.
- Timeouts, connection errors, HTTP 429 and 5xx are retried ``max_retries`` times with exponential backoff
  (``retry_backoff_s * 2**n``); other HTTP errors are raised at once.
"""
import logging
import os
import random
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

from .images import image_content_part  # noqa: F401  (re-exported)
from .keys import DUMMY_KEY, KeyFileError, redact, redact_obj, resolve_key

log = logging.getLogger("osmag_llm.llm")

RESPONSE_FORMATS = ("json_schema", "json_object", "text", "auto")
_LADDER = ["json_schema", "json_object", "text"]


class ChatError(Exception):
    """Any failure of a chat completion.  Messages never contain the API key."""


class ChatTimeout(ChatError):
    """The server did not answer within ``timeout_s`` (after all retries)."""


class ChatHTTPError(ChatError):
    """The server answered with an HTTP error status (``.status``), or could not be reached (``status == 0``)."""

    def __init__(self, message: str, status: int = 0):
        super().__init__(message)
        self.status = status


class ChatBadResponse(ChatError):
    """The server answered 2xx but the body is not a usable chat completion (garbage, no choices, no content)."""


@dataclass
class ChatConfig:
    base_url: str = "https://api.openai.com/v1"
    model: str = "gpt-4o-mini"
    api_key_env: str = "OPENAI_API_KEY"     # name of the environment variable holding the key (never the key)
    api_key_file: str = ""                  # file holding the key (mode 0600); used first when it exists
    max_response_bytes: int = 8 * 1024 * 1024   # a larger body (raw or decoded) is refused
    temperature: float = 0.0
    timeout_s: float = 30.0                 # per attempt
    max_retries: int = 2                    # extra attempts on timeouts / connection errors / 429 / 5xx
    response_format: str = "auto"           # json_schema | json_object | text | auto
    retry_backoff_s: float = 0.5
    schema_name: str = "answer"
    seed: Optional[int] = None
    extra_body: Dict[str, Any] = field(default_factory=dict)   # server-specific options (vLLM, Ollama, ...)

    def __post_init__(self) -> None:
        if self.response_format not in RESPONSE_FORMATS:
            raise ValueError("ChatConfig.response_format must be one of %s, got '%s'"
                             % ("|".join(RESPONSE_FORMATS), self.response_format))
        if not self.base_url:
            raise ValueError("ChatConfig.base_url is empty")
        if not self.model:
            raise ValueError("ChatConfig.model is empty")
        if self.timeout_s <= 0:
            raise ValueError("ChatConfig.timeout_s must be > 0, got %r" % self.timeout_s)
        if self.max_retries < 0:
            raise ValueError("ChatConfig.max_retries must be >= 0, got %r" % self.max_retries)
        if not (self.timeout_s < 1e6):
            raise ValueError("ChatConfig.timeout_s must be finite and < 1e6 s, got %r" % self.timeout_s)
        if not 1024 <= self.max_response_bytes <= 1 << 30:
            raise ValueError("ChatConfig.max_response_bytes must be in [1024, 2^30], got %r" % self.max_response_bytes)

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "ChatConfig":
        """Build from a dict (ROS params / YAML); unknown keys raise ValueError naming them."""
        known = set(cls.__dataclass_fields__)  # type: ignore[attr-defined]
        bad = sorted(k for k in d if k not in known)
        if bad:
            raise ValueError("unknown chat config key(s): %s (known: %s)" % (", ".join(bad), ", ".join(sorted(known))))
        kw = dict(d)
        for k, conv in (("temperature", float), ("timeout_s", float), ("retry_backoff_s", float),
                        ("max_retries", int), ("max_response_bytes", int)):
            if k in kw:
                try:
                    kw[k] = conv(kw[k])
                except (TypeError, ValueError):
                    raise ValueError("chat config '%s' must be a number, got %r" % (k, kw[k]))
        return cls(**kw)


@dataclass
class ChatReply:
    text: str
    tokens_in: int = 0
    tokens_out: int = 0
    latency_s: float = 0.0
    model: str = ""
    raw: Dict[str, Any] = field(default_factory=dict, repr=False)
    response_format: str = "text"           # the level actually used
    attempts: int = 1


def _import_openai():
    try:
        import openai  # noqa: F401
    except ImportError as e:
        raise ChatError("the Python package 'openai' (<2.3) is not installed (pip install 'openai<2.3'): %s" % e)
    return openai


def api_key_from_env(var: str) -> str:
    """The key in ``$var``, or the dummy ``EMPTY`` when unset (local servers need none)."""
    v = os.environ.get(var, "") if var else ""
    return v.strip() or DUMMY_KEY


def _too_large(e: BaseException) -> bool:
    from .bounded_http import ResponseTooLarge
    while e is not None:
        if isinstance(e, ResponseTooLarge):
            return True
        e = e.__cause__ or e.__context__
    return False


class OpenAIChat:
    """Chat completions against one OpenAI-compatible server.  Thread-safe for sequential use per thread."""

    def __init__(self, cfg: ChatConfig):
        self.cfg = cfg
        self._client = None
        self._transport = None
        self._key = DUMMY_KEY             # kept only to redact it; never logged
        self._client_key_hash = None  # type: Optional[int]
        self._format = None  # type: Optional[str]   # remembered level after a downgrade

    def __repr__(self) -> str:
        return "OpenAIChat(base_url=%r, model=%r, api_key_env=%r)" % (self.cfg.base_url, self.cfg.model,
                                                                        self.cfg.api_key_env)

    # ---- internals -----------------------------------------------------------------------------------------------
    def _get_client(self):
        openai = _import_openai()
        try:
            key, source = resolve_key(self.cfg.api_key_file, self.cfg.api_key_env)
        except KeyFileError as e:
            raise ChatError("chat: %s" % e) from None
        kh = hash(key)
        if self._client is None or kh != self._client_key_hash:
            import httpx
            from .bounded_http import BoundedTransport
            if key == DUMMY_KEY:
                log.debug("chat: no key file and $%s not set; using a dummy key (fine for local servers)",
                          self.cfg.api_key_env)
            else:
                log.debug("chat: API key from %s", source)
            self._transport = BoundedTransport(max_bytes=self.cfg.max_response_bytes)
            http = httpx.Client(transport=self._transport, timeout=self.cfg.timeout_s, follow_redirects=False)
            self._client = openai.OpenAI(base_url=self.cfg.base_url, api_key=key, timeout=self.cfg.timeout_s,
                                         max_retries=0, http_client=http)
            self._client_key_hash = kh
            self._key = key
        return self._client

    def _start_level(self, json_schema: Optional[dict]) -> str:
        if self._format is not None:
            lvl = self._format
        elif self.cfg.response_format in ("json_schema", "auto"):
            lvl = "json_schema"
        else:
            lvl = self.cfg.response_format
        if lvl == "json_schema" and json_schema is None:
            lvl = "json_object" if self.cfg.response_format != "text" else "text"
        return lvl

    def _response_format(self, level: str, json_schema: Optional[dict], strict: bool = False) -> Optional[dict]:
        if level == "json_schema":
            return {"type": "json_schema",
                    "json_schema": {"name": self.cfg.schema_name, "schema": json_schema, "strict": bool(strict)}}
        if level == "json_object":
            return {"type": "json_object"}
        return None

    def _short(self, e: BaseException) -> str:
        return _short(e, self.cfg.api_key_env, key=self._key)

    def _describe(self) -> str:
        return "%s (model %s)" % (self.cfg.base_url, self.cfg.model)

    # ---- API -----------------------------------------------------------------------------------------------------
    def complete(self, messages: List[Dict[str, Any]], json_schema: Optional[dict] = None,
                 max_tokens: Optional[int] = None, deadline: Optional[float] = None,
                 strict: bool = False) -> ChatReply:
        """One chat completion.  ``messages`` are OpenAI-format dicts (content may be a list of parts, e.g. from
        :func:`image_content_part`).  ``deadline`` (``time.monotonic()``): no attempt or backoff runs past it (each
        attempt's timeout is cut to the time left; none left -> :class:`ChatTimeout`).  ``strict``: the
        ``json_schema`` level asks for strict structured output.  Raises :class:`ChatError` subclasses."""
        openai = _import_openai()
        client = self._get_client()
        level = self._start_level(json_schema)
        t0 = time.monotonic()
        attempts = 0
        retries_left = self.cfg.max_retries
        backoff = max(0.0, self.cfg.retry_backoff_s)
        while True:
            attempts += 1
            kw = {"model": self.cfg.model, "messages": messages, "temperature": self.cfg.temperature}
            if max_tokens:
                kw["max_tokens"] = int(max_tokens)
            if self.cfg.seed is not None:
                kw["seed"] = self.cfg.seed
            rf = self._response_format(level, json_schema, strict)
            if deadline is not None:
                left = deadline - time.monotonic()
                if left <= 0.05:
                    raise ChatTimeout("chat: no time left for %s within the request's deadline" % self._describe())
                kw["timeout"] = min(self.cfg.timeout_s, left)
            if rf is not None:
                kw["response_format"] = rf
            if self.cfg.extra_body:
                kw["extra_body"] = dict(self.cfg.extra_body)
            try:
                with self._transport.deadline(time.monotonic() + kw.get("timeout", self.cfg.timeout_s)):
                    resp = client.chat.completions.create(**kw)
            except openai.APITimeoutError:
                err = ChatTimeout("chat: no answer from %s within %.1f s" % (self._describe(),
                                                                              kw.get("timeout", self.cfg.timeout_s)))
            except openai.APIConnectionError as e:
                if _too_large(e):
                    raise ChatBadResponse("chat: %s sent a body over max_response_bytes (%d bytes)"
                                          % (self._describe(), self.cfg.max_response_bytes)) from None
                err = ChatHTTPError("chat: cannot reach %s: %s" % (self._describe(), self._short(e)), 0)
            except openai.APIStatusError as e:
                status = int(getattr(e, "status_code", 0) or 0)
                if status == 400 and rf is not None:
                    nxt = _LADDER[_LADDER.index(level) + 1]
                    log.warning("chat: %s rejected response_format=%s (HTTP 400: %s); retrying with %s",
                                self._describe(), level, self._short(e), nxt)
                    level = nxt
                    continue
                if status in (401, 403):
                    raise ChatHTTPError("chat: %s refused the request (HTTP %d); check the API key in $%s"
                                        % (self._describe(), status, self.cfg.api_key_env),
                                        status) from None
                err = ChatHTTPError("chat: %s answered HTTP %d: %s" % (self._describe(), status, self._short(e)),
                                    status)
                if not (status == 429 or status >= 500):
                    raise err from None
            except openai.APIResponseValidationError as e:
                raise ChatBadResponse("chat: %s sent an unusable body: %s"
                                      % (self._describe(), self._short(e))) from None
            except openai.OpenAIError as e:
                raise ChatError("chat: %s: %s" % (self._describe(), self._short(e))) from None
            except (ValueError, TypeError, KeyError, AttributeError) as e:  # body that is not a chat completion
                raise ChatBadResponse("chat: %s sent an unusable body: %s: %s"
                                      % (self._describe(), type(e).__name__, self._short(e))) from None
            else:
                reply = self._reply(resp, t0, level, attempts)
                if level != self._start_level(json_schema):
                    self._format = level    # remember a downgrade that worked
                return reply
            if retries_left <= 0:
                raise err from None
            retries_left -= 1
            wait = backoff * (1.0 + 0.25 * random.random())
            if deadline is not None and time.monotonic() + wait >= deadline - 0.05:
                raise err from None
            log.warning("%s; retrying in %.2f s (%d retries left)", err, wait, retries_left)
            if wait > 0:
                time.sleep(wait)
            backoff *= 2.0

    def _reply(self, resp, t0: float, level: str, attempts: int) -> ChatReply:
        if isinstance(resp, str):  # openai returns the text when the body is not JSON
            raise ChatBadResponse("chat: %s sent a body that is not JSON: %r"
                                  % (self._describe(), redact(resp[:120], self._key)))
        try:
            choices = resp.choices
        except AttributeError:
            raise ChatBadResponse("chat: %s sent no 'choices'" % self._describe())
        if not choices:
            raise ChatBadResponse("chat: %s sent an empty 'choices' list" % self._describe())
        msg = getattr(choices[0], "message", None)
        text = getattr(msg, "content", None) if msg is not None else None
        if text is None:
            raise ChatBadResponse("chat: %s sent a reply without message content" % self._describe())
        usage = getattr(resp, "usage", None)
        tin = int(getattr(usage, "prompt_tokens", 0) or 0) if usage is not None else 0
        tout = int(getattr(usage, "completion_tokens", 0) or 0) if usage is not None else 0
        try:
            raw = redact_obj(resp.model_dump(), self._key)
        except Exception:  # noqa: BLE001 (raw is informative only)
            raw = {}
        return ChatReply(text=redact(str(text), self._key), tokens_in=tin, tokens_out=tout,
                         latency_s=time.monotonic() - t0,
                         model=redact(str(getattr(resp, "model", "") or self.cfg.model), self._key), raw=raw,
                         response_format=level, attempts=attempts)

    def list_models(self) -> List[str]:
        """``GET /models`` (a cheap reachability check)."""
        openai = _import_openai()
        try:
            return [m.id for m in self._get_client().models.list()]
        except openai.OpenAIError as e:
            raise ChatError("chat: cannot list models of %s: %s" % (self.cfg.base_url, self._short(e)))


def _short(e: BaseException, key_env: str, limit: int = 200, key: str = "") -> str:
    """One line of an exception's text, with the API key (should a server echo it) redacted."""
    s = " ".join(str(e).split())
    for k in (key, os.environ.get(key_env, "").strip() if key_env else ""):
        s = redact(s, k)
    return s if len(s) <= limit else s[:limit] + "..."
