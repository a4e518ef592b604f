#!/usr/bin/env python3
"""Rendering benchmark (issue 4): whole-process `osmag render` per map and level, then the in-process figures of
osmag_bench_render, on the synthetic 150-area 2-level map (bench/make_bench_map.py), the demo map and every map of
../shared/maps.  Prints markdown tables for docs/rendering.md.

    /usr/bin/python3 bench/bench_render.py [--bin-dir DIR] [--repeat 20] [--resolution 0.05]

DIR defaults to $OSMAG_LLM_BIN_DIR, else .ws/catkin/devel/lib/osmag_llm.  If the costmap layer benchmark
(osmag_bench_render_layer, built when costmap_2d is found) is there too, run bench/bench_render_layer.sh for it.
"""
import argparse
import glob
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def whole_process(binary, path, level, resolution, repeat, out_prefix):
    """Median wall ms and max RSS (MB) of `osmag_render MAP --level L --resolution R --out PREFIX`."""
    cmd = [binary, path, "--resolution", str(resolution), "--out", out_prefix]
    if level is not None:
        cmd += ["--level", level]
    walls = []
    rss = 0.0
    last = ""
    for _ in range(repeat + 1):
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        out, err = p.communicate()
        walls.append((time.perf_counter() - t0) * 1000.0)
        if p.returncode != 0:
            raise RuntimeError("%s failed: %s" % (" ".join(cmd), err.strip()))
        last = out
    # peak RSS of one more run: GNU time forks from a small process (a fork of this Python would count its pages)
    if os.access("/usr/bin/time", os.X_OK):
        p = subprocess.run(["/usr/bin/time", "-f", "%M"] + cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                           universal_newlines=True)
        rss = float(p.stderr.strip().splitlines()[-1]) / 1024.0
    else:
        rss = float("nan")
    return statistics.median(walls[1:]), rss, last


def parse_ms(stdout):
    parse = render = write = None
    for line in stdout.splitlines():
        if "parse " in line and line.startswith("map:"):
            parse = float(line.rsplit("parse ", 1)[1].split(" ms")[0])
        if line.startswith("level "):
            render = float(line.split("render ")[1].split(" ms")[0])
            write = float(line.split("write ")[1].split(" ms")[0])
    return parse, render, write


def levels_of(path):
    sys.path.insert(0, os.path.join(REPO, "src"))
    from osmag_llm.map import load_map
    return load_map(path).levels()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin-dir", default=os.environ.get("OSMAG_LLM_BIN_DIR",
                                                        os.path.join(REPO, ".ws", "catkin", "devel", "lib",
                                                                     "osmag_llm")))
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--resolution", type=float, default=0.05)
    args = ap.parse_args()
    render = os.path.join(args.bin_dir, "osmag_render")
    bench = os.path.join(args.bin_dir, "osmag_bench_render")
    for b in (render, bench):
        if not os.access(b, os.X_OK):
            sys.exit("not built: %s (make build, or --bin-dir)" % b)
    tmp = tempfile.mkdtemp(prefix="osmag_bench_render_")
    synth = os.path.join(tmp, "bench150.osm")
    subprocess.check_call([sys.executable, os.path.join(HERE, "make_bench_map.py"), synth])
    maps = [synth, os.path.join(REPO, "maps", "demo_building.osm")]
    maps += sorted(glob.glob(os.path.join(REPO, "..", "shared", "maps", "*.osm")))

    print("\nwhole process `osmag_render MAP --level L --resolution %.2f --out PREFIX` (median of %d runs):\n"
          % (args.resolution, args.repeat))
    print("| map | level | wall ms | parse ms | render ms | write ms | max RSS MB |")
    print("|---|---|---|---|---|---|---|")
    for path in maps:
        name = os.path.splitext(os.path.basename(path))[0]
        res = args.resolution if "cad_small" not in name else 0.5  # cad_small.osm is not to scale (2 km wide)
        for level in levels_of(path):
            wall, rss, out = whole_process(render, path, level, res, args.repeat, os.path.join(tmp, name))
            p, r, w = parse_ms(out)
            print("| %s | %s | %.1f | %.1f | %.1f | %.1f | %.1f |" % (name + ("" if res == args.resolution
                                                                              else " (%.2f m)" % res),
                                                                     level, wall, p, r, w, rss))
    print("\nin process (osmag_bench_render):\n")
    sys.stdout.flush()
    subprocess.check_call([bench, "--resolution", str(args.resolution), "--repeat", str(args.repeat)] + maps)


if __name__ == "__main__":
    main()
