"""``osmag eval MAP QUERIES``: score the retriever on a query set (offline by default); see docs/evaluation.md."""
import logging
import os
import sys
from ..cli.numbers import max_mb
from ..cli.outputs import refuse_inputs


def add_parser(sub) -> None:
    sp = sub.add_parser("eval", help="retrieval metrics on a query set: first-room accuracy, success@k, MRR, "
                                     "node hit, per query kind",
                        description="Run the retriever (offline by default) over a ground-truth query file "
                                    "(maps/demo_building_queries.json format) and print the metrics per query kind "
                                    "as a Markdown table; see docs/evaluation.md.")
    sp.add_argument("map", help="semantic-osmAG .osm file")
    sp.add_argument("queries", help="query file (JSON list of {query, kind, object, rooms, level?})")
    sp.add_argument("--backend", choices=("offline", "openai"), help="default: the config's backend (offline)")
    sp.add_argument("--k", type=int, nargs="+", default=[1, 3], metavar="K",
                    help="success@k cut-offs (default: 1 3)")
    sp.add_argument("--json", metavar="OUT", help="write the full report (every query) as JSON ('-' = stdout)")
    sp.add_argument("--markdown", metavar="OUT", help="write the Markdown report to a file")
    sp.add_argument("--plots", metavar="DIR", help="also draw success@k by kind, MRR and the latency histogram "
                                                   "as PNGs into DIR (matplotlib)")
    sp.add_argument("--max-rooms", type=int, default=0, help="rooms per answer; 0 = config default (3)")
    sp.add_argument("--config", help="YAML retrieval settings (config/retrieval.yaml format)")
    sp.add_argument("--model-dir", help="offline model directory (model.onnx + tokenizer.json)")
    sp.add_argument("--cache-dir", help="embedding cache directory ('none' = memory only)")
    sp.add_argument("--response-cache", action="store_true",
                    help="reuse cached answers (default off: every query is really asked)")
    sp.add_argument("--base-url", help="OpenAI-compatible server, e.g. http://localhost:11434/v1")
    sp.add_argument("--model", help="LLM model name")
    sp.add_argument("--api-key-env", help="environment variable holding the API key (default OPENAI_API_KEY)")
    sp.add_argument("--max-mb", type=max_mb, default=200.0, help="refuse map files larger than this (default 200)")
    sp.add_argument("-q", "--quiet", action="store_true", help="print only the summary table, not the misses")
    sp.set_defaults(fn=cmd_eval)


def cmd_eval(args) -> int:
    from ..llm.venv import add_workspace_venv
    add_workspace_venv()      # `osmag` runs with the system python: make .ws/venv's packages importable
    from ..map import load_map
    from ..map.xml_io import write_atomic
    from ..retrieval.config import RetrievalConfig, load_yaml
    from ..retrieval.embedder import ModelDirError
    from ..retrieval.retriever import Retriever
    from .queries import check_against_map, load_queries
    from .report import report_json, report_markdown
    from .retrieval_eval import evaluate_retrieval
    logging.basicConfig(level=logging.ERROR, format="%(levelname)s %(message)s")
    refuse_inputs({"--json": args.json if args.json != "-" else None, "--markdown": args.markdown},
                  {"map": args.map, "query file": args.queries})
    if args.plots:
        from .plots import plots_available
        if plots_available(args.plots):
            sys.stderr.write("osmag eval: error: --plots: %s\n" % plots_available(args.plots))
            return 1
    queries = load_queries(args.queries)
    m = load_map(args.map, max_bytes=int(args.max_mb * 1024 * 1024))
    check_against_map(queries, m, args.queries)
    d = load_yaml(args.config) if args.config else {}
    for key, val in (("backend", args.backend), ("model_dir", args.model_dir), ("cache_dir", args.cache_dir)):
        if val:
            d[key] = val
    d["response_cache"] = bool(args.response_cache)
    chat = dict(d.get("chat") or {})
    for key, val in (("base_url", args.base_url), ("model", args.model), ("api_key_env", args.api_key_env)):
        if val:
            chat[key] = val
    if chat:
        d["chat"] = chat
    rt = Retriever(m, RetrievalConfig.from_dict(d))
    if rt.cfg.backend == "offline":
        try:
            rt.warm_up()      # embed the map now: a missing model dir is one error line, not 79 failed queries
        except ModelDirError as e:
            sys.stderr.write("osmag eval: error: offline retriever unusable: %s\n" % e)
            return 1
    rep = evaluate_retrieval(rt, queries, ks=args.k, max_rooms=args.max_rooms,
                             meta={"map": os.path.basename(args.map), "queries_file": os.path.basename(args.queries)})
    md = report_markdown(rep, misses=not args.quiet)
    if args.json == "-":
        sys.stdout.write(report_json(rep) + "\n")
    else:
        sys.stdout.write(md)
        if args.json:
            write_atomic(args.json, (report_json(rep) + "\n").encode("utf-8"))
    if args.markdown:
        write_atomic(args.markdown, (report_markdown(rep) + ("" if md.endswith("\n") else "\n")).encode("utf-8"))
    if args.plots:
        from .plots import retrieval_plots
        for p in retrieval_plots(rep.to_dict(), args.plots, inputs=[args.map, args.queries]):
            sys.stderr.write("osmag eval: plot %s\n" % p)
    errors = rep.summary["all"]["errors"]
    if errors:
        sys.stderr.write("osmag eval: %d of %d queries did not succeed (see the misses)\n"
                         % (errors, len(queries)))
    return 1 if errors == len(queries) else 0
