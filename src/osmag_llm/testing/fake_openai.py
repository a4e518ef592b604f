"""A local HTTP server speaking the OpenAI chat-completions API, with scripted replies (for tests; stdlib only).

    from osmag_llm.testing.fake_openai import FakeOpenAIServer
    with FakeOpenAIServer([{"content": '{"rooms": []}'}, {"status": 500}]) as srv:
        cfg = ChatConfig(base_url=srv.base_url, model="fake")
        ...
        assert srv.requests[0]["json"]["messages"][0]["role"] == "system"

Endpoints: ``POST /v1/chat/completions`` and ``GET /v1/models`` (also without the ``/v1`` prefix).

A *script* is a list of reply dicts consumed one per chat request (the last one repeats when the list runs out),
or a callable ``f(request_json) -> reply dict``.  A reply dict may hold:

``status`` (int, default 200)
    HTTP status.  Non-2xx replies carry an OpenAI-style ``{"error": {...}}`` body unless ``raw_body`` is given.
``content`` (str or None, default "")
    The assistant message content of a 200 reply.
``delay_s`` (float, default 0)
    Sleep before answering (simulates a slow server / a client timeout).
``usage`` (dict)
    ``{"prompt_tokens": .., "completion_tokens": .., "total_tokens": ..}``; default: rough counts.
``raw_body`` (bytes or str)
    Sent verbatim instead of a JSON body (garbage tests).
``content_type`` (str)
    Overrides the Content-Type header (default ``application/json``).
``error`` (str)
    Error message of a non-2xx reply.
``reject_response_format`` (bool)
    Answer 400 when the request carries a ``response_format`` (a server without structured output).
``model`` (str)
    The ``model`` field of the reply (default: the requested model).

Every request is recorded in ``server.requests`` as ``{"path", "method", "headers" (dict), "json" (or None),
"body" (bytes)}``.
"""
import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any, Callable, Dict, List, Optional, Union

Reply = Dict[str, Any]
Script = Union[List[Reply], Callable[[Dict[str, Any]], Reply]]


def chat_completion_body(content: Optional[str], model: str = "fake-model",
                         usage: Optional[Dict[str, int]] = None, finish_reason: str = "stop") -> Dict[str, Any]:
    """The JSON body of a successful chat-completions reply."""
    if usage is None:
        n_out = max(1, len(content or "") // 4)
        usage = {"prompt_tokens": 10, "completion_tokens": n_out, "total_tokens": 10 + n_out}
    return {
        "id": "chatcmpl-fake",
        "object": "chat.completion",
        "created": int(time.time()),
        "model": model,
        "choices": [{"index": 0, "message": {"role": "assistant", "content": content},
                     "finish_reason": finish_reason, "logprobs": None}],
        "usage": usage,
    }


class _Handler(BaseHTTPRequestHandler):
    server_version = "FakeOpenAI/1.0"
    protocol_version = "HTTP/1.1"

    def log_message(self, fmt, *args):  # keep test output clean
        pass

    def _send(self, status: int, body: bytes, content_type: str = "application/json") -> None:
        try:
            self.send_response(status)
            self.send_header("Content-Type", content_type)
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)
            self.wfile.flush()
        except (BrokenPipeError, ConnectionResetError, ConnectionAbortedError, OSError):
            pass  # the client gave up (timeout test)

    def _record(self, body: bytes) -> Dict[str, Any]:
        try:
            js = json.loads(body.decode("utf-8")) if body else None
        except (ValueError, UnicodeDecodeError):
            js = None
        rec = {"path": self.path, "method": self.command, "headers": dict(self.headers.items()), "json": js,
               "body": body}
        with self.server.lock:  # type: ignore[attr-defined]
            self.server.requests.append(rec)  # type: ignore[attr-defined]
        return rec

    def do_GET(self):  # noqa: N802
        self._record(b"")
        path = self.path.split("?", 1)[0].rstrip("/")
        if path in ("/v1/models", "/models"):
            body = {"object": "list", "data": [{"id": m, "object": "model", "created": 0, "owned_by": "fake"}
                                               for m in self.server.models]}  # type: ignore[attr-defined]
            self._send(200, json.dumps(body).encode())
        else:
            self._send(404, json.dumps({"error": {"message": "not found: %s" % path, "type": "not_found"}}).encode())

    def do_POST(self):  # noqa: N802
        n = int(self.headers.get("Content-Length") or 0)
        body = self.rfile.read(n) if n > 0 else b""
        rec = self._record(body)
        path = self.path.split("?", 1)[0].rstrip("/")
        if path not in ("/v1/chat/completions", "/chat/completions"):
            self._send(404, json.dumps({"error": {"message": "not found: %s" % path, "type": "not_found"}}).encode())
            return
        req = rec["json"] if isinstance(rec["json"], dict) else {}
        reply = self.server.next_reply(req)  # type: ignore[attr-defined]
        delay = float(reply.get("delay_s", 0.0) or 0.0)
        if delay > 0:
            time.sleep(delay)
        if reply.get("reject_response_format") and "response_format" in req:
            self._send(400, json.dumps({"error": {"message": "response_format is not supported",
                                                  "type": "invalid_request_error",
                                                  "param": "response_format"}}).encode())
            return
        status = int(reply.get("status", 200))
        ctype = reply.get("content_type", "application/json")
        if "raw_body" in reply:
            raw = reply["raw_body"]
            self._send(status, raw.encode("utf-8") if isinstance(raw, str) else bytes(raw), ctype)
            return
        if status >= 300:
            err = {"error": {"message": reply.get("error", "scripted error %d" % status),
                             "type": "server_error" if status >= 500 else "invalid_request_error"}}
            self._send(status, json.dumps(err).encode(), ctype)
            return
        out = chat_completion_body(reply.get("content", ""), reply.get("model") or req.get("model") or "fake-model",
                                   reply.get("usage"))
        self._send(status, json.dumps(out).encode(), ctype)


class _Server(ThreadingHTTPServer):
    daemon_threads = True
    allow_reuse_address = True


class FakeOpenAIServer:
    """A real HTTP server on 127.0.0.1 (ephemeral port) answering chat-completions requests from a script."""

    def __init__(self, script: Optional[Script] = None, models: Optional[List[str]] = None):
        self._script = script if script is not None else [{"content": "ok"}]
        self._index = 0
        self._httpd = None  # type: Optional[_Server]
        self._thread = None  # type: Optional[threading.Thread]
        self.models = list(models or ["fake-model"])
        self.requests = []  # type: List[Dict[str, Any]]
        self.lock = threading.Lock()

    # ---- script --------------------------------------------------------------------------------------------------
    def set_script(self, script: Script) -> None:
        with self.lock:
            self._script = script
            self._index = 0

    def next_reply(self, req: Dict[str, Any]) -> Reply:
        with self.lock:
            script = self._script
            if callable(script):
                pass
            else:
                if not script:
                    return {"content": ""}
                i = min(self._index, len(script) - 1)
                self._index += 1
                return dict(script[i])
        return dict(script(req) or {})

    @property
    def chat_requests(self) -> List[Dict[str, Any]]:
        """Recorded POST /chat/completions requests (their JSON bodies), in order."""
        with self.lock:
            return [r["json"] for r in self.requests if r["method"] == "POST" and r["path"].rstrip("/").endswith(
                "/chat/completions")]

    # ---- lifecycle -----------------------------------------------------------------------------------------------
    def start(self) -> "FakeOpenAIServer":
        if self._httpd is not None:
            return self
        httpd = _Server(("127.0.0.1", 0), _Handler)
        httpd.requests = self.requests  # type: ignore[attr-defined]
        httpd.lock = self.lock  # type: ignore[attr-defined]
        httpd.models = self.models  # type: ignore[attr-defined]
        httpd.next_reply = self.next_reply  # type: ignore[attr-defined]
        self._httpd = httpd
        self._thread = threading.Thread(target=httpd.serve_forever, kwargs={"poll_interval": 0.05},
                                        name="FakeOpenAIServer", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        if self._httpd is None:
            return
        self._httpd.shutdown()
        self._httpd.server_close()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self._httpd = None
        self._thread = None

    @property
    def port(self) -> int:
        if self._httpd is None:
            raise RuntimeError("FakeOpenAIServer is not running")
        return int(self._httpd.server_address[1])

    @property
    def base_url(self) -> str:
        return "http://127.0.0.1:%d/v1" % self.port

    def __enter__(self) -> "FakeOpenAIServer":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()
