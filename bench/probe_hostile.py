#!/usr/bin/env python3
"""Hostile-input probe (issue #13): misbehaving LLM servers against the chat client, malformed maps against the
map tools; prints the counts tried / ok / clear error / crash / hang (and key leaks).  Bounded: every tool run has a
timeout, every chat request a wall-clock watchdog.  Local stand-in servers on 127.0.0.1 only; no network.

    .ws/venv/bin/python bench/probe_hostile.py [--maps 24] [--seed 13] [--tools py,cpp] [--quick]

Map tools: `osmag info`, `osmag strip` (Python), `osmag_dump`, `osmag_render --no-write` (C++; skipped when not
built).  A run is *ok* (exit 0), a *clear error* (exit 1/2 with one stderr line holding "error:"), a *crash*
(signal, other exit code, traceback, or several stderr lines) or a *hang* (over --timeout).
"""
import argparse
import os
import random
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "src"))
sys.path.insert(0, os.path.join(REPO, "test", "python"))

from hostile_maps import corridor_map, nested_map  # noqa: E402
from osmag_llm.resources import find_binary  # noqa: E402

SENTINEL = "sk-probe-SENTINEL-55aa0f19c3"
LLM_MODES = ("drip", "huge", "gzip_bomb", "brace_flood", "key_echo", "bad_json", "hang", "truncated", "gzip_ok")


# ------------------------------------------------------------------------------------------- malformed maps
def _base_maps():
    d = os.path.join(REPO, "test", "data", "maps")
    return [open(os.path.join(d, f), "rb").read() for f in sorted(os.listdir(d)) if f.endswith(".osm")]


def malformed_maps(n, rng):
    """(name, bytes or None for a FIFO) pairs: hand-picked hostile cases, then random mutants of the test vectors."""
    base = _base_maps()
    two = base[0]
    out = [("deep_3000", nested_map(3000).encode()), ("corridor_3000_doors", corridor_map(3000).encode()),
           ("nul_after_root", two + b"\0"), ("fifo", None), ("empty", b""), ("not_xml", b"\x89PNG\r\n"),
           ("utf16", two.decode().encode("utf-16")), ("doctype", b"<?xml version='1.0'?><!DOCTYPE x [<!ENTITY a "
                                                                   b"'b'>]><osm>&a;</osm>"),
           ("projected_xy", two.replace(b"lat=", b"y=").replace(b"lon=", b"x=")),
           ("huge_attr", two.replace(b"<osm ", b"<osm junk='" + b"A" * 5000000 + b"' ", 1)),
           ("deep_xml", b"<osm>" + b"<a>" * 100000 + b"</a>" * 100000 + b"</osm>"),
           ("lat_inf", two.replace(b"lat='31.0", b"lat='inf", 1)), ("level_nan", two.replace(b"v='1'", b"v='nan'")),
           ("ref_loop", two.replace(b"v='floor'", b"v='room_a'"))]
    while len(out) < n:
        src = rng.choice(base)
        k = rng.randrange(4)
        b = bytearray(src)
        if k == 0:
            b = b[:rng.randrange(len(b))]
        elif k == 1:
            for _ in range(rng.randint(1, 8)):
                b[rng.randrange(len(b))] = rng.randrange(256)
        elif k == 2:
            i = rng.randrange(len(b))
            b[i:i] = rng.choice([b"<", b"'", b"&", b"\xff\xfe", b"]]>", b"<!--", b"&#0;", b"-1e999"])
        else:
            i, j = sorted(rng.randrange(len(b)) for _ in range(2))
            b[i:i] = b[i:j]
        out.append(("mutant_%03d_%d" % (len(out), k), bytes(b)))
    return out[:n] if n >= 14 else out[:n]


def classify(rc, err, timed_out):
    if timed_out:
        return "hang"
    lines = [x for x in err.splitlines() if x.strip()]
    if rc == 0:
        return "ok"
    if rc in (1, 2) and "Traceback" not in err and 1 <= len(lines) <= 2 and "error" in lines[-1]:
        return "clear error"
    return "crash"


def run_tool(argv, timeout):
    t = time.monotonic()
    try:
        r = subprocess.run(argv, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                           timeout=timeout)
        return classify(r.returncode, r.stderr.decode("utf-8", "replace"), False), time.monotonic() - t, r.stderr
    except subprocess.TimeoutExpired:
        return "hang", time.monotonic() - t, b""


def probe_maps(args, counts, worst):
    osmag = [sys.executable, os.path.join(REPO, "scripts", "osmag")]
    tools = []
    if "py" in args.tools:
        tools += [("osmag info", osmag + ["info"]), ("osmag strip", osmag + ["strip"])]
    if "cpp" in args.tools:
        for name, extra in (("osmag_dump", []), ("osmag_render", ["--no-write", "--all-levels"])):
            b = find_binary(name)
            if b:
                tools.append((name, [b] + extra))
            else:
                print("  (%s not built: skipped)" % name)
    rng = random.Random(args.seed)
    with tempfile.TemporaryDirectory() as d:
        for name, data in malformed_maps(args.maps, rng):
            p = os.path.join(d, name + ".osm")
            if data is None:
                os.mkfifo(p)
            else:
                with open(p, "wb") as f:
                    f.write(data)
            for tname, argv in tools:
                kind, dt, err = run_tool(argv + [p], args.timeout)
                counts.setdefault(tname, {}).setdefault(kind, 0)
                counts[tname][kind] += 1
                if kind in ("crash", "hang"):
                    worst.append("%s on %s: %s %s" % (tname, name, kind, err.decode("utf-8", "replace")[-300:]))


# ------------------------------------------------------------------------------------------------ LLM servers
def probe_llm(args, counts, worst):
    from osmag_llm.llm import ChatConfig, ChatError, OpenAIChat, NotJSON, extract_json
    from osmag_llm.testing.hostile_llm import HostileLLMServer
    os.environ["OSMAG_PROBE_KEY"] = SENTINEL
    try:
        import openai  # noqa: F401  (the chat client's HTTP layer; without it every mode fails alike)
        modes = LLM_MODES
    except ImportError:
        print("  chat client: skipped, this Python has no 'openai' package (run the probe with .ws/venv/bin/python)")
        modes = ()
    c = counts.setdefault("chat client", {})
    for mode in modes:
        with HostileLLMServer(mode, size=64 * 1024 * 1024, interval_s=0.2) as srv:
            cfg = ChatConfig(base_url=srv.base_url, model="probe", api_key_env="OSMAG_PROBE_KEY", timeout_s=2.0,
                             max_retries=1, retry_backoff_s=0.05)
            box = {}

            def call():
                try:
                    box["reply"] = OpenAIChat(cfg).complete([{"role": "user", "content": "where is the cup?"}])
                except ChatError as e:
                    box["error"] = e
                except BaseException as e:  # noqa: BLE001 (the probe counts it)
                    box["crash"] = e
            t = time.monotonic()
            th = threading.Thread(target=call, daemon=True)
            th.start()
            th.join(args.timeout)
            dt = time.monotonic() - t
            if th.is_alive() or dt > 2 * 2.0 + 3.0:
                kind = "hang"
            elif "crash" in box:
                kind = "crash"
            elif "error" in box:
                kind = "clear error"
                if SENTINEL in str(box["error"]):
                    kind = "leak"
            else:
                r = box["reply"]
                kind = "leak" if SENTINEL in r.text + r.model + repr(r.raw) else "ok"
            c[kind] = c.get(kind, 0) + 1
            print("  %-12s %-11s %5.2f s" % (mode, kind, dt))
            if kind in ("crash", "hang", "leak"):
                worst.append("chat %s: %s %r" % (mode, kind, box.get("crash") or box.get("error")))
    j = counts.setdefault("extract_json", {})
    for name, text in (("{ x 10M", "{" * 10000000), ("{ x 1M", "{" * 1000000), ("[ x 1M", "[" * 1000000),
                       ("deep []", "[" * 100000 + "]" * 100000), ("<think> x 100k", "<think>" * 100000)):
        t = time.monotonic()
        try:
            extract_json(text)
            kind = "ok"
        except NotJSON:
            kind = "clear error"
        except BaseException:  # noqa: BLE001
            kind = "crash"
        dt = time.monotonic() - t
        kind = "hang" if dt > 2.0 else kind
        j[kind] = j.get(kind, 0) + 1
        print("  extract_json %-15s %-11s %.3f s" % (name, kind, dt))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--maps", type=int, default=24, help="malformed maps (default 24: 14 hand-made + mutants)")
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--tools", default="py,cpp", help="py, cpp or both (default py,cpp)")
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds before a run counts as a hang")
    ap.add_argument("--no-llm", action="store_true", help="skip the LLM servers")
    ap.add_argument("--no-maps", action="store_true", help="skip the malformed maps")
    args = ap.parse_args()
    counts, worst = {}, []
    t0 = time.monotonic()
    if not args.no_llm:
        print("hostile LLM servers (chat timeout 2 s, 1 retry, 64 MB bodies, 8 MB limit):")
        probe_llm(args, counts, worst)
    if not args.no_maps:
        print("malformed maps (%d) x tools:" % args.maps)
        probe_maps(args, counts, worst)
    kinds = ("ok", "clear error", "crash", "hang", "leak")
    print("\n%-14s %6s %6s %12s %6s %6s %6s" % (("target", "tried") + kinds))
    for target, c in counts.items():
        print("%-14s %6d %6d %12d %6d %6d %6d" % ((target, sum(c.values())) + tuple(c.get(k, 0) for k in kinds)))
    total = {k: sum(c.get(k, 0) for c in counts.values()) for k in kinds}
    print("%-14s %6d %6d %12d %6d %6d %6d" % (("all", sum(total.values())) + tuple(total[k] for k in kinds)))
    for w in worst:
        print("  ! " + w)
    print("(%.0f s)" % (time.monotonic() - t0))
    return 1 if total["crash"] or total["hang"] or total["leak"] else 0


if __name__ == "__main__":
    sys.exit(main())
