#!/usr/bin/env python3
"""Aggregate the published-baseline runs of bench/run_benchmark_baseline.sh into Markdown tables: per map and query
kind, mean [min, max] over the seeds of the retrieval metrics (osmag eval --json) and of the search metrics
(eval_sim_search --json), the executive and the baseline sweep.  DIR: mean [min, max] over the seeds that have a
qualifying query, (n = qualifying queries over all seeds).

    bench/baseline_tables.py OUTDIR            # OUTDIR/<map>/seed<N>/{retrieval,search}.json (+ OUTDIR/demo/...)
"""
import glob
import json
import os
import sys

KINDS = ["static", "constrained", "constrained_floor", "relocated", "unmapped", "viewpoint_only", "all"]
TITLES = {"static": "static (o)", "constrained": "constrained (o, r)", "constrained_floor": "constrained (o, r, f)",
          "relocated": "relocated", "unmapped": "never mapped", "viewpoint_only": "viewpoint only", "all": "all"}


def _load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def _stat(vals, pct=True):
    vals = [v for v in vals if v is not None]
    if not vals:
        return "–"
    f = (lambda v: "%.0f" % (100 * v)) if pct else (lambda v: "%.2f" % v)
    mean = sum(vals) / len(vals)
    if len(vals) == 1:
        return f(mean)
    return "%s [%s, %s]" % (f(mean), f(min(vals)), f(max(vals)))


def retrieval_groups(rep):
    """Per kind (constrained split by level) from the per-query list: first-room accuracy, success@3, n."""
    groups = {}
    for q in rep["queries"]:
        k = q["kind"] + ("_floor" if q["kind"] == "constrained" and "level" in q else "")
        for g in (k, "all"):
            groups.setdefault(g, []).append(q)
    out = {}
    for k, qs in groups.items():
        stale = [q["stale_hit"] for q in qs if "stale_hit" in q]
        out[k] = {"n": len(qs), "first": sum(1 for q in qs if q["rank"] == 1) / len(qs),
                  "at3": sum(1 for q in qs if q["rank"] is not None and q["rank"] <= 3) / len(qs),
                  "stale": (sum(1 for s in stale if s) / len(stale)) if stale else None}
    return out


def table_for(run_dirs, title):
    ret = [retrieval_groups(_load(os.path.join(d, "retrieval.json"))) for d in run_dirs
           if os.path.exists(os.path.join(d, "retrieval.json"))]
    sea = [_load(os.path.join(d, "search.json")) for d in run_dirs if os.path.exists(os.path.join(d, "search.json"))]
    lines = ["#### %s (%d seed%s)" % (title, len(run_dirs), "" if len(run_dirs) == 1 else "s"), "",
             "| kind | n | first room % | success@3 % | search SR % | SPL | DIR % | nodes | sweep SR % | sweep SPL |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for k in KINDS:
        r = [x[k] for x in ret if k in x]
        e = [x["executive"][k] for x in sea if k in x["executive"]]
        s = [x["sweep"][k] for x in sea if k in x.get("sweep", {})]
        if not r and not e:
            continue
        n = "%d" % round(sum(x["n"] for x in (r or e)) / len(r or e))
        first = _stat([x["first"] for x in r])
        if k == "relocated" and r:
            first += " (stale node returned: %s)" % _stat([x["stale"] for x in r])
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            TITLES[k] if k != "all" else "**all**", n, first, _stat([x["at3"] for x in r]),
            _stat([x["sr"] for x in e]), _stat([x["spl"] for x in e], False),
            _stat([x["dir"] for x in e]) + (" (n %d)" % sum(x["dir_n"] for x in e) if e else ""),
            _stat([x["nodes_visited"] for x in e], False), _stat([x["sr"] for x in s]),
            _stat([x["spl"] for x in s], False)))
    skipped = {}
    for x in sea:
        for why, n in x.get("skipped", {}).items():
            skipped[why] = skipped.get(why, 0) + n
    walls = [x["meta"]["wall_s"] for x in sea]
    if skipped:
        lines.append("")
        lines.append("Skipped (all seeds): " + ", ".join("%d %s" % (n, w) for w, n in sorted(skipped.items())))
    if walls:
        lines.append("")
        lines.append("Search wall time per seed: %s s (mean [min, max])." % _stat(walls, False))
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) != 2:
        sys.stderr.write("usage: bench/baseline_tables.py OUTDIR\n")
        return 2
    root = sys.argv[1]
    out = []
    for mdir in sorted(glob.glob(os.path.join(root, "*"))):
        if not os.path.isdir(mdir) or os.path.basename(mdir).startswith("_"):
            continue
        runs = sorted(glob.glob(os.path.join(mdir, "seed*"))) or [mdir]
        out.append(table_for(runs, os.path.basename(mdir)))
    sys.stdout.write("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
