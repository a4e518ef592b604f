"""Tables and JSON of the simulated search evaluation (per kind: SR, SPL, DIR, distances, nodes; the executive and
the baseline sweep side by side)."""
import json
from typing import Any, Dict, Sequence

from .report import pct, table

TITLES = {"static": "static (o)", "constrained": "constrained (o, r)", "constrained_floor": "constrained (o, r, f)",
          "relocated": "relocated", "unmapped": "never mapped", "viewpoint_only": "viewpoint only",
          "all": "**all**"}


def _f(v, fmt="%.3f") -> str:
    return "–" if v is None else fmt % v


def search_markdown(ex: Dict[str, Dict[str, Any]], sw: Dict[str, Dict[str, Any]], skipped: Dict[str, int]) -> str:
    header = ["kind", "n", "SR", "SPL", "DIR (n)", "l mean", "p mean", "nodes", "on the way",
              "sweep SR", "sweep SPL", "sweep p", "sweep rooms"]
    rows = []
    for k, r in ex.items():
        s = sw.get(k, {})
        rows.append([TITLES.get(k, k), str(r["n"]), pct(r["sr"]), _f(r["spl"]),
                     "%s (%d)" % (pct(r["dir"]), r["dir_n"]) if r["dir_n"] else "–",
                     _f(r["l_mean"], "%.1f"), _f(r["p_mean"], "%.1f"), _f(r["nodes_visited"], "%.2f"),
                     str(r["on_the_way"]), pct(s.get("sr")), _f(s.get("spl")), _f(s.get("p_mean"), "%.1f"),
                     _f(s.get("nodes_visited"), "%.2f")])
    out = table(header, rows)
    if skipped:
        out += "\nskipped: %s\n" % ", ".join("%d %s" % (n, why) for why, n in skipped.items())
    return out


def search_json(results: Sequence, ex, sw, skipped, meta) -> str:
    return json.dumps({"meta": meta, "executive": ex, "sweep": sw, "skipped": skipped,
                       "episodes": [r.to_dict() for r in results]}, indent=1, sort_keys=True)
