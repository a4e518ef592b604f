"""Misbehaving OpenAI-compatible servers on 127.0.0.1 (tests and bench/probe_hostile.py; stdlib only).

    with HostileLLMServer("drip") as srv:
        ChatConfig(base_url=srv.base_url, ...)

Modes (each answers every request the same way):
``drip``        a valid reply, one byte every ``interval_s`` (headers included)
``huge``        a valid 200 reply whose content is ``size`` bytes of text
``gzip_bomb``   ``Content-Encoding: gzip``: a small body that inflates to ``size`` bytes
``brace_flood`` a valid reply whose content is ``size`` characters of ``{``
``key_echo``    a valid reply whose content (and model name) repeat the Authorization key sent
``bad_json``    200 with a body that is not JSON
``hang``        reads the request and never answers (holds the connection until stopped)
``truncated``   announces a long Content-Length, sends half, closes
``gzip_ok``     a valid reply, gzip-encoded (the control case of ``gzip_bomb``)
"""
import json
import socket
import threading
import time
import zlib
from typing import List, Optional

MODES = ("drip", "huge", "gzip_bomb", "brace_flood", "key_echo", "bad_json", "hang", "truncated", "gzip_ok")


def _completion(content: str, model: str = "hostile") -> bytes:
    return json.dumps({"id": "x", "object": "chat.completion", "created": 0, "model": model,
                       "choices": [{"index": 0, "message": {"role": "assistant", "content": content},
                                    "finish_reason": "stop"}],
                       "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2}}).encode()


def _gzip_of_spaces(n: int) -> bytes:
    """A gzip stream of n spaces (~1/1000 of n), built chunk by chunk."""
    c = zlib.compressobj(9, zlib.DEFLATED, 16 + zlib.MAX_WBITS)
    out = []
    block = b" " * (1 << 20)
    left = n
    while left > 0:
        out.append(c.compress(block[:min(left, len(block))]))
        left -= len(block)
    out.append(c.flush())
    return b"".join(out)


class HostileLLMServer:
    def __init__(self, mode: str, size: int = 16 * 1024 * 1024, interval_s: float = 0.5, port: int = 0):
        if mode not in MODES:
            raise ValueError("mode must be one of %s" % ", ".join(MODES))
        self.mode, self.size, self.interval_s = mode, int(size), float(interval_s)
        self._stop = threading.Event()
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._sock.bind(("127.0.0.1", int(port)))
        self._sock.listen(16)
        self._sock.settimeout(0.2)
        self.port = self._sock.getsockname()[1]
        self.base_url = "http://127.0.0.1:%d/v1" % self.port
        self.requests = 0
        self.keys_seen = []  # type: List[str]
        self._threads = []  # type: List[threading.Thread]
        self._bomb = _gzip_of_spaces(self.size) if mode == "gzip_bomb" else b""

    # ---- lifecycle
    def __enter__(self) -> "HostileLLMServer":
        t = threading.Thread(target=self._serve, daemon=True)
        t.start()
        self._threads.append(t)
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def stop(self) -> None:
        self._stop.set()
        for t in self._threads:
            t.join(timeout=2.0)
        self._sock.close()

    def _serve(self) -> None:
        while not self._stop.is_set():
            try:
                conn, _ = self._sock.accept()
            except socket.timeout:
                continue
            except OSError:
                return
            t = threading.Thread(target=self._handle, args=(conn,), daemon=True)
            t.start()
            self._threads.append(t)

    # ---- one connection
    def _read_request(self, conn) -> Optional[dict]:
        conn.settimeout(5.0)
        data = b""
        while b"\r\n\r\n" not in data:
            chunk = conn.recv(65536)
            if not chunk:
                return None
            data += chunk
        head, body = data.split(b"\r\n\r\n", 1)
        headers = {}
        for line in head.split(b"\r\n")[1:]:
            k, _, v = line.partition(b":")
            headers[k.strip().lower().decode()] = v.strip().decode("latin-1")
        n = int(headers.get("content-length", "0") or 0)
        while len(body) < n:
            chunk = conn.recv(65536)
            if not chunk:
                break
            body += chunk
        return headers

    def _send(self, conn, data: bytes) -> None:
        if self.mode != "drip":
            conn.sendall(data)
            return
        for i in range(len(data)):
            if self._stop.wait(self.interval_s):
                return
            conn.sendall(data[i:i + 1])

    def _handle(self, conn) -> None:
        try:
            headers = self._read_request(conn)
            if headers is None:
                return
            self.requests += 1
            key = headers.get("authorization", "").replace("Bearer ", "")
            self.keys_seen.append(key)
            m, enc = self.mode, ""
            if m == "hang":
                self._stop.wait(600)
                return
            if m == "huge":
                body = _completion("x" * self.size)
            elif m == "gzip_bomb":
                body, enc = self._bomb, "gzip"
            elif m == "brace_flood":
                body = _completion("{" * self.size)
            elif m == "key_echo":
                body = _completion('{"rooms": [], "note": "your key is %s"}' % key, model="echo-" + key)
            elif m == "gzip_ok":
                c = zlib.compressobj(6, zlib.DEFLATED, 16 + zlib.MAX_WBITS)
                body, enc = c.compress(_completion('{"a": 1}')) + c.flush(), "gzip"
            elif m == "bad_json":
                body = b"<html>this is not json</html>"
            else:
                body = _completion('{"rooms": []}')
            length = len(body) * (2 if m == "truncated" else 1)
            head = ("HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: %d\r\n%s"
                    "Connection: close\r\n\r\n" % (length, "Content-Encoding: %s\r\n" % enc if enc else ""))
            self._send(conn, head.encode() + body)
        except OSError:
            pass
        finally:
            try:
                conn.close()
            except OSError:
                pass
