"""An httpx transport that bounds what one chat request may cost: total time and response size.

- **Total time**: every socket read, write and connect of a request has its timeout cut to the time left before the
  request's deadline (set per thread with :meth:`BoundedTransport.deadline`), so a server that drips one byte per
  second (in the headers or the body) cannot stretch a request past ``timeout_s``: the read that crosses the deadline
  raises ``httpx.ReadTimeout`` (``openai.APITimeoutError``).
- **Size**: the body is read here, not by httpx: at most ``max_bytes`` on the wire and at most ``max_bytes`` after
  gzip/deflate decoding (a gzip bomb stops at the limit, never inflating it); other encodings are not offered
  (``Accept-Encoding: gzip, deflate``) and are refused when sent anyway.
"""
import threading
import time
import zlib
from contextlib import contextmanager
from typing import Optional

import httpcore
import httpx

DEFAULT_MAX_BYTES = 8 * 1024 * 1024   # a chat completion is a few kB; images go up, never down
_CHUNK = 64 * 1024


class ResponseTooLarge(httpx.DecodingError):
    """The body (raw or decoded) is over the limit."""


class _Clock(threading.local):
    deadline = None  # type: Optional[float]


def _cut(timeout: Optional[float], clock: _Clock, what: str, exc) -> Optional[float]:
    if clock.deadline is None:
        return timeout
    left = clock.deadline - time.monotonic()
    if left <= 0:
        raise exc("the request's total time ran out (%s)" % what)
    return left if timeout is None else min(timeout, left)


class _Stream(httpcore.NetworkStream):
    def __init__(self, inner, clock: _Clock):
        self._inner = inner
        self._clock = clock

    def read(self, max_bytes: int, timeout: Optional[float] = None) -> bytes:
        return self._inner.read(max_bytes, _cut(timeout, self._clock, "reading", httpcore.ReadTimeout))

    def write(self, buffer: bytes, timeout: Optional[float] = None) -> None:
        return self._inner.write(buffer, _cut(timeout, self._clock, "writing", httpcore.WriteTimeout))

    def close(self) -> None:
        self._inner.close()

    def start_tls(self, ssl_context, server_hostname=None, timeout=None):
        t = _cut(timeout, self._clock, "TLS handshake", httpcore.ConnectTimeout)
        return _Stream(self._inner.start_tls(ssl_context, server_hostname, t), self._clock)

    def get_extra_info(self, info: str):
        return self._inner.get_extra_info(info)


class _Backend(httpcore.NetworkBackend):
    def __init__(self, inner, clock: _Clock):
        self._inner = inner
        self._clock = clock

    def connect_tcp(self, host, port, timeout=None, local_address=None, socket_options=None):
        t = _cut(timeout, self._clock, "connecting", httpcore.ConnectTimeout)
        return _Stream(self._inner.connect_tcp(host, port, t, local_address, socket_options), self._clock)

    def connect_unix_socket(self, path, timeout=None, socket_options=None):
        t = _cut(timeout, self._clock, "connecting", httpcore.ConnectTimeout)
        return _Stream(self._inner.connect_unix_socket(path, t, socket_options), self._clock)

    def sleep(self, seconds: float) -> None:
        self._inner.sleep(seconds)


class BoundedTransport(httpx.HTTPTransport):
    def __init__(self, max_bytes: int = DEFAULT_MAX_BYTES, **kw):
        super().__init__(**kw)
        self.max_bytes = int(max_bytes)
        self._clock = _Clock()
        pool = getattr(self, "_pool", None)
        if pool is None or not hasattr(pool, "_network_backend"):
            raise RuntimeError("httpcore has no ConnectionPool._network_backend: the time bound cannot be installed")
        pool._network_backend = _Backend(pool._network_backend, self._clock)

    @contextmanager
    def deadline(self, t: Optional[float]):
        """Within the block, this thread's requests end by ``t`` (``time.monotonic()``; None = no bound)."""
        old = self._clock.deadline
        self._clock.deadline = t
        try:
            yield
        finally:
            self._clock.deadline = old

    def handle_request(self, request: httpx.Request) -> httpx.Response:
        request.headers["Accept-Encoding"] = "gzip, deflate"
        resp = super().handle_request(request)
        try:
            body = self._read_body(resp)
        finally:
            resp.close()
        headers = [(k, v) for k, v in resp.headers.multi_items()
                   if k.lower() not in ("content-encoding", "content-length", "transfer-encoding")]
        return httpx.Response(resp.status_code, headers=headers, content=body, request=request,
                              extensions={k: v for k, v in resp.extensions.items() if k != "network_stream"})

    def _read_body(self, resp: httpx.Response) -> bytes:
        enc = resp.headers.get("content-encoding", "identity").strip().lower()
        if enc in ("gzip", "x-gzip"):
            dec = zlib.decompressobj(16 + zlib.MAX_WBITS)
        elif enc == "deflate":
            dec = zlib.decompressobj(zlib.MAX_WBITS)  # zlib-wrapped; raw deflate is retried below
        elif enc in ("identity", ""):
            dec = None
        else:
            raise httpx.DecodingError("the server sent Content-Encoding %r, which this client does not accept" % enc)
        raw = 0
        out = []
        size = 0
        for chunk in resp.stream:
            raw += len(chunk)
            if raw > self.max_bytes:
                raise ResponseTooLarge("response body over %d bytes" % self.max_bytes)
            if dec is None:
                piece = chunk
            else:
                try:
                    piece = dec.decompress(chunk, self.max_bytes + 1 - size)
                except zlib.error:
                    if enc == "deflate" and not out and size == 0:
                        dec = zlib.decompressobj(-zlib.MAX_WBITS)
                        piece = dec.decompress(chunk, self.max_bytes + 1 - size)
                    else:
                        raise httpx.DecodingError("corrupt %s body" % enc)
                if dec.unconsumed_tail:
                    raise ResponseTooLarge("response body over %d bytes once decoded (%s)" % (self.max_bytes, enc))
            size += len(piece)
            if size > self.max_bytes:
                raise ResponseTooLarge("response body over %d bytes once decoded (%s)" % (self.max_bytes, enc))
            out.append(piece)
        return b"".join(out)
