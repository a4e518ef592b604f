#!/usr/bin/env python3
"""Serve a GGUF model with llama.cpp's OpenAI-compatible server (PyPI ``xllamacpp``) on 127.0.0.1 (``make test-llm``).

    serve_gguf.py MODEL.gguf [--port 0] [--ctx 8192] [--threads 2] [--ready-file FILE]

``--port 0`` picks a free port.  When the server answers, the base URL (``http://127.0.0.1:PORT/v1``) is printed
on one line and written to ``--ready-file``; the process then serves until it gets SIGTERM/SIGINT.
"""
import argparse
import os
import signal
import socket
import sys
import time


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("model")
    ap.add_argument("--port", type=int, default=0)
    ap.add_argument("--ctx", type=int, default=8192)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--alias", default="gemma-3-270m")
    ap.add_argument("--ready-file", default="")
    ap.add_argument("--template", default="gemma", help="llama.cpp chat template name (default gemma)")
    a = ap.parse_args()
    if not os.path.isfile(a.model):
        sys.stderr.write("serve_gguf: model file %s does not exist\n" % a.model)
        return 1
    try:
        import xllamacpp as xlc
    except ImportError as e:
        sys.stderr.write("serve_gguf: the Python package 'xllamacpp' is not installed: %s\n" % e)
        return 1
    port = a.port or free_port()
    p = xlc.CommonParams()
    p.model.path = a.model
    p.model_alias = a.alias
    p.n_ctx = a.ctx
    p.n_parallel = 1
    p.cpuparams.n_threads = a.threads
    p.cpuparams_batch.n_threads = a.threads
    p.hostnames = ["127.0.0.1"] if isinstance(p.hostnames, list) else "127.0.0.1"
    p.port = port
    p.n_gpu_layers = 0
    p.use_jinja = False
    p.chat_template = a.template    # llama.cpp built-in template name (the GGUF has none usable)
    server = xlc.Server(p)  # noqa: F841 (keeps the server alive)
    url = "http://127.0.0.1:%d/v1" % port
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1.0):
                break
        except OSError:
            time.sleep(0.2)
    else:
        sys.stderr.write("serve_gguf: the server did not open port %d within 120 s\n" % port)
        return 1
    print(url, flush=True)
    if a.ready_file:
        tmp = a.ready_file + ".tmp"
        with open(tmp, "w") as f:
            f.write(url + "\n")
        os.replace(tmp, a.ready_file)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    while not stop:
        time.sleep(0.2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
