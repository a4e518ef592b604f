"""Reports of an evaluation: Markdown tables (for docs and terminals) and JSON (for scripts and CI artifacts).

:func:`report_markdown` / :func:`report_json` take a :class:`~.retrieval_eval.RetrievalReport`;
:func:`navigation_markdown` / :func:`navigation_json` a list of :class:`~.metrics.Episode`.
"""
import json
from typing import Any, Dict, List, Optional, Sequence

from . import metrics

KIND_TITLES = {"static": "static", "constrained": "constrained", "viewpoint_only": "viewpoint only",
               "unmapped": "unmapped", "relocated": "relocated", "all": "**all**"}


def pct(v: Optional[float]) -> str:
    return "–" if v is None else "%.1f %%" % (100.0 * v)


def _num(v: Optional[float], fmt: str = "%.3f") -> str:
    return "–" if v is None else fmt % v


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def summary_table(summary: Dict[str, Dict[str, Any]], ks: Sequence[int]) -> str:
    header = ["kind", "n", "first room"] + ["success@%d" % k for k in ks if k != 1] + ["MRR", "node hit"]
    rows = []
    for kind, r in summary.items():
        row = [KIND_TITLES.get(kind, kind), str(r["n"]),
               "%d/%d (%s)" % (r["first_room_count"], r["n"], pct(r["first_room"]))]
        row += [pct(r["success@%d" % k]) for k in ks if k != 1]
        node = ("%s (n=%d)" % (pct(r["node_hit"]), r["node_n"])) if r["node_n"] else "–"
        if "stale_hit" in r:
            node = "stale node returned: %s" % pct(r["stale_hit"])
        row += [_num(r["mrr"]), node]
        rows.append(row)
    return table(header, rows)


def report_markdown(rep, misses: bool = True) -> str:
    """The summary table per query kind, then (``misses``) every query whose first room was not acceptable."""
    meta = rep.meta
    out = []
    title = "Retrieval evaluation"
    if meta.get("map"):
        title += ": `%s`" % meta["map"]
    out.append("## %s\n" % title)
    bits = ["%s: %s" % (k, meta[k]) for k in ("queries_file", "backend", "queries", "wall_s") if k in meta]
    if bits:
        out.append("; ".join(bits) + "\n")
    out.append(summary_table(rep.summary, rep.ks))
    if misses:
        ms = rep.misses()
        if ms:
            out.append("Misses (first room not acceptable):\n")
            rows = [[s.kind, s.q.query.replace("|", "\\|"), ", ".join(s.rooms) or "(%s)" % s.outcome,
                     ", ".join(s.q.rooms) + (" (level %s)" % s.q.level if s.q.level else ""),
                     str(s.rank) if s.rank else "–"] for s in ms]
            out.append(table(["kind", "query", "returned rooms", "acceptable", "rank"], rows))
    return "\n".join(out)


def report_json(rep, indent: int = 1) -> str:
    return json.dumps(rep.to_dict(), indent=indent, sort_keys=False)


# ---- navigation ------------------------------------------------------------------------------------------------
def navigation_summary(episodes: Sequence[metrics.Episode]) -> Dict[str, Any]:
    return {"n": len(episodes), "sr": metrics.success_rate(episodes), "spl": metrics.spl(episodes),
            "nodes_visited_mean": metrics.nodes_visited_mean(episodes),
            "path_mean_m": (sum(e.path_m for e in episodes) / len(episodes)) if episodes else None,
            "shortest_mean_m": (sum(e.shortest_m for e in episodes) / len(episodes)) if episodes else None}


def navigation_markdown(episodes: Sequence[metrics.Episode]) -> str:
    rows = [[e.name.replace("|", "\\|"), "yes" if e.success else "no", "%.2f" % e.shortest_m, "%.2f" % e.path_m,
             "%.3f" % e.spl_term(), str(e.nodes_visited)] for e in episodes]
    s = navigation_summary(episodes)
    rows.append(["**all (%d)**" % s["n"], "SR %s" % pct(s["sr"]), _num(s["shortest_mean_m"], "%.2f"),
                 _num(s["path_mean_m"], "%.2f"), "SPL %s" % _num(s["spl"]), _num(s["nodes_visited_mean"], "%.2f")])
    return table(["episode", "success", "l (m)", "p (m)", "S·l/max(p,l)", "nodes visited"], rows)


def navigation_json(episodes: Sequence[metrics.Episode]) -> str:
    eps = [{"name": e.name, "success": e.success, "shortest_m": e.shortest_m, "path_m": e.path_m,
            "spl_term": e.spl_term(), "nodes_visited": e.nodes_visited} for e in episodes]  # type: List[dict]
    return json.dumps({"summary": navigation_summary(episodes), "episodes": eps}, indent=1)
