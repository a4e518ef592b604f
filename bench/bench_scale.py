#!/usr/bin/env python3
"""Scale benchmark of the map tools (issue #13): synthetic buildings of 1k / 5k / 50k rooms (bench/make_bench_map.py
--rooms N --levels 2 --refs name|id), and per map the wall time and peak RSS of the Python `osmag info` and
`osmag strip` (whole processes), the C++ load (osmag_bench_map_parse, in process) and one level rendered at 0.1 m
(osmag_render --no-write; its own render time and the whole process).  Prints a table (docs/hardening.md).

    /usr/bin/python3 bench/bench_scale.py [--rooms 1000 5000 50000] [--refs name id] [--keep DIR] [--repeat N]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "src"))
from osmag_llm.resources import find_binary  # noqa: E402

OSMAG = os.path.join(REPO, "scripts", "osmag")


def run(argv, timeout):
    """(wall s, stdout, exit code) of one child process; a timeout is (inf, b"", -9)."""
    t = time.monotonic()
    try:
        r = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, timeout=timeout)
    except subprocess.TimeoutExpired:
        return float("inf"), b"", -9
    return time.monotonic() - t, r.stdout, r.returncode


def run_rss(argv, timeout):
    """(wall s, peak RSS MB, exit code) of one child process (os.wait4: that child's own rusage)."""
    t = time.monotonic()
    with open(os.devnull, "wb") as null:
        p = subprocess.Popen(argv, stdout=null, stderr=null)
        deadline = t + timeout
        while True:
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid:
                p.returncode = os.waitstatus_to_exitcode(status) if hasattr(os, "waitstatus_to_exitcode") else status
                return time.monotonic() - t, ru.ru_maxrss / 1024.0, p.returncode
            if time.monotonic() > deadline:
                p.kill()
                os.wait4(p.pid, 0)
                return float("inf"), float("nan"), -9
            time.sleep(0.01)


def measure(py, bench, render, path, timeout):
    """One round on one map, every tool once in turn: (info s, info MB, strip s, strip MB, C++ load s, C++ MB,
    render s, render process s); nan where a tool is missing or fails."""
    info_s, info_mb, _ = run_rss([py, OSMAG, "info", path], timeout)
    strip_s, strip_mb, _ = run_rss([py, OSMAG, "strip", path], timeout)
    load_s = load_mb = rend_s = rend_proc = float("nan")
    if bench:
        _, out, rc = run([bench, "--repeat", "1", path], timeout)
        cols = out.decode().strip().splitlines()[-1].split() if rc == 0 else []
        if len(cols) >= 10:
            load_s, load_mb = float(cols[5]) / 1000.0, float(cols[8]) / 1024.0
    if render:
        rend_proc, out, rc = run([render, path, "--level", "1", "--resolution", "0.1", "--no-write",
                                  "--extent", "level", "--max-cells", "1000000000"], timeout)
        m = re.search(r"render ([0-9.]+) ms", out.decode())
        if m:
            rend_s = float(m.group(1)) / 1000.0
    return info_s, info_mb, strip_s, strip_mb, load_s, load_mb, rend_s, rend_proc


def median(xs):
    xs = sorted(xs)
    k = len(xs) // 2
    return xs[k] if len(xs) % 2 else 0.5 * (xs[k - 1] + xs[k])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rooms", type=int, nargs="+", default=[1000, 5000, 50000])
    ap.add_argument("--refs", nargs="+", default=["name", "id"], choices=["name", "id"])
    ap.add_argument("--levels", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--keep", help="write the maps here (default: a temporary directory)")
    ap.add_argument("--repeat", type=int, default=1,
                    help="rounds per map, the tools in turn each round: times are the medians (this host's speed "
                         "drifts by 1.5x within minutes), peak RSS the largest (default 1)")
    args = ap.parse_args()
    if args.repeat < 1:
        ap.error("--repeat must be at least 1")
    py = sys.executable
    bench = find_binary("osmag_bench_map_parse")
    render = find_binary("osmag_render")
    d = args.keep or tempfile.mkdtemp(prefix="osmag_scale_")
    os.makedirs(d, exist_ok=True)
    rows = []
    hdr = ("rooms", "refs", "MB", "py info s", "py info MB", "py strip s", "py strip MB", "C++ load s", "C++ MB",
           "render 0.1 m s", "render proc s")
    print(("%6s %5s %6s" + " %10s" * 8) % hdr)
    for n in args.rooms:
        for refs in args.refs:
            path = os.path.join(d, "rooms%d_%s.osm" % (n, refs))
            if not os.path.exists(path):
                subprocess.run([py, os.path.join(HERE, "make_bench_map.py"), path, "--rooms", str(n), "--levels",
                                str(args.levels), "--refs", refs], check=True, stdout=subprocess.DEVNULL)
            mb = os.path.getsize(path) / 1e6
            runs = [measure(py, bench, render, path, args.timeout) for _ in range(args.repeat)]
            cols = list(zip(*runs))
            # times: the median of the rounds; peak RSS: the largest
            info_s, info_mb, strip_s, strip_mb, load_s, load_mb, rend_s, rend_proc = [
                (max if k in (1, 3, 5) else median)(c) for k, c in enumerate(cols)]
            row = (n, refs, mb, info_s, info_mb, strip_s, strip_mb, load_s, load_mb, rend_s, rend_proc)
            rows.append(row)
            print(("%6d %5s %6.1f" + " %10.2f" * 8) % row, flush=True)
    if not args.keep:
        for f in os.listdir(d):
            os.unlink(os.path.join(d, f))
        os.rmdir(d)
    return 0


if __name__ == "__main__":
    sys.exit(main())
