"""``osmag retrieve MAP "query"``: ask the retriever without a ROS master (offline by default)."""
import json
import logging
import sys

from .result import SUCCESS
from ..cli.numbers import max_mb


def add_parser(sub) -> None:
    sp = sub.add_parser("retrieve", help="where is an object? ranked rooms and response nodes (no ROS needed)",
                        description="Answer a retrieval query on a map with the offline embedded retriever (default) "
                                    "or an OpenAI-compatible LLM server; see docs/retrieval.md.")
    sp.add_argument("map", help="semantic-osmAG .osm file")
    sp.add_argument("query", help='free text, e.g. "pillow in the living room on floor 0"')
    sp.add_argument("--backend", choices=("offline", "openai"), help="default: the config's backend (offline)")
    sp.add_argument("--mode", choices=("one_stage", "two_stage", "auto"), help="LLM prompting mode (default auto)")
    sp.add_argument("--config", help="YAML settings (config/retrieval.yaml format)")
    sp.add_argument("--model-dir", help="offline model directory (model.onnx + tokenizer.json)")
    sp.add_argument("--prompt-dir", help="prompt templates directory (default config/prompts)")
    sp.add_argument("--cache-dir", help="embedding + response cache directory ('none' = memory only)")
    sp.add_argument("--no-cache", action="store_true", help="do not use the response cache")
    sp.add_argument("--base-url", help="OpenAI-compatible server, e.g. http://localhost:11434/v1")
    sp.add_argument("--model", help="LLM model name")
    sp.add_argument("--api-key-env", help="environment variable holding the API key (default OPENAI_API_KEY)")
    sp.add_argument("--max-rooms", type=int, default=0, help="0 = config default (3)")
    sp.add_argument("--max-nodes", type=int, default=0, help="nodes per room; 0 = config default (3)")
    sp.add_argument("--max-mb", type=max_mb, default=200.0, help="refuse map files larger than this (default 200)")
    sp.add_argument("--robot-level", default="", help="the robot's level (its rooms first; a floor in the query wins)")
    sp.add_argument("--exclude", action="append", default=[], metavar="ID",
                    help="stable node id never to answer (repeatable)")
    sp.add_argument("--searched", action="append", default=[], metavar="ROOM_ID",
                    help="stable id of a room already searched: ranked lower (repeatable)")
    sp.add_argument("--timeout", type=float, default=0.0,
                    help="whole request in seconds (0 = request_timeout_s); the offline fallback's time is kept")
    sp.add_argument("--json", action="store_true", help="print the whole result as JSON")
    sp.add_argument("-v", "--verbose", action="store_true", help="log what the retriever does")
    sp.set_defaults(fn=cmd_retrieve)
    add_rooms_parser(sub)


def add_rooms_parser(sub) -> None:
    sp = sub.add_parser("rooms", help="each room's types with probabilities (offline room typing)",
                        description="List each room of a map with its most likely room types and their "
                                    "probabilities, from its name, usage tag, description, objects and viewpoint "
                                    "items (osmag_llm.retrieval.room_typing; needs the offline model).")
    sp.add_argument("map", help="semantic-osmAG .osm file")
    sp.add_argument("--top", type=int, default=3, help="types per room (default 3)")
    sp.add_argument("--json", action="store_true", help="print JSON: [{room_id, name, levels, types: {type: p}}]")
    sp.add_argument("--model-dir", help="offline model directory (model.onnx + tokenizer.json)")
    sp.add_argument("--cache-dir", help="embedding cache directory ('none' = memory only)")
    sp.add_argument("--max-mb", type=max_mb, default=200.0, help="refuse map files larger than this (default 200)")
    sp.set_defaults(fn=cmd_rooms)


def cmd_rooms(args) -> int:
    from ..llm.venv import add_workspace_venv
    add_workspace_venv()
    from ..map import load_map
    from .config import RetrievalConfig
    from .embedder import ModelDirError
    from .retriever import Retriever
    if not 1 <= args.top <= 30:
        sys.stderr.write("osmag rooms: error: --top must be in 1..30, got %d\n" % args.top)
        return 1
    d = {"response_cache": False}
    for key, val in (("model_dir", args.model_dir), ("cache_dir", args.cache_dir)):
        if val:
            d[key] = val
    m = load_map(args.map, max_bytes=int(args.max_mb * 1024 * 1024))
    try:
        off = Retriever(m, RetrievalConfig.from_dict(d)).offline()
    except ModelDirError as e:
        sys.stderr.write("osmag rooms: error: offline model unavailable: %s\n" % e)
        return 1
    rows = []
    for i, a in enumerate(off.rooms):
        ev = off.typing.evidence[i]
        rows.append({"room_id": a.sid, "name": a.name, "levels": list(a.levels),
                     "types": dict((t, round(p, 3)) for t, p in off.typing.top(i, args.top)),
                     "named": ev["named"], "described": ev["described"], "items": ev["items"]})
    if args.json:
        print(json.dumps(rows, indent=1))
        return 0
    from ..log_text import log_text     # a name with a line break stays on its row
    for r in rows:
        src = "named" if r["named"] else ("described" if r["described"] else "inferred")
        name, levels = log_text(r["name"])[:28], log_text(";".join(r["levels"]))
        print("%-9s %-28s L%-5s %-9s %s" % (r["room_id"], name, levels, src,
                                            ", ".join("%s %.2f" % (t, p) for t, p in r["types"].items())))
    return 0


def cmd_retrieve(args) -> int:
    from ..llm.venv import add_workspace_venv
    add_workspace_venv()      # `osmag` runs with the system python: make .ws/venv's packages importable
    from ..map import load_map
    from .config import RetrievalConfig, load_yaml
    from .retriever import Retriever
    logging.basicConfig(level=logging.INFO if args.verbose else logging.ERROR, format="%(levelname)s %(message)s")
    d = load_yaml(args.config) if args.config else {}
    for key, val in (("backend", args.backend), ("mode", args.mode), ("model_dir", args.model_dir),
                     ("prompt_dir", args.prompt_dir), ("cache_dir", args.cache_dir)):
        if val:
            d[key] = val
    if args.no_cache:
        d["response_cache"] = False
    chat = dict(d.get("chat") or {})
    for key, val in (("base_url", args.base_url), ("model", args.model), ("api_key_env", args.api_key_env)):
        if val:
            chat[key] = val
    if chat:
        d["chat"] = chat
    cfg = RetrievalConfig.from_dict(d)
    m = load_map(args.map, max_bytes=int(args.max_mb * 1024 * 1024))
    res = Retriever(m, cfg).retrieve(args.query, max_rooms=args.max_rooms, max_nodes=args.max_nodes,
                                     robot_level=args.robot_level, exclude=args.exclude, searched=args.searched,
                                     timeout_s=args.timeout)
    if args.json:
        print(json.dumps(res.to_dict(), indent=1))
    else:
        print_result(res)
    if res.outcome != SUCCESS:
        sys.stderr.write("osmag retrieve: %s: %s\n" % (res.outcome_name, res.message))
        return 1
    return 0


def print_result(res) -> None:
    flags = [res.backend or "?", "%.0f ms" % (res.latency_s * 1000.0)]
    if res.cached:
        flags.append("cached")
    if res.fallback_used:
        flags.append("FALLBACK")
    if res.tokens_in or res.tokens_out:
        flags.append("tokens %d in / %d out" % (res.tokens_in, res.tokens_out))
    print("query: %s  (%s)" % (res.query, ", ".join(flags)))
    room = None
    k = 0
    for n in res.nodes:
        if n.room_id != room:
            room = n.room_id
            k += 1
            print("%d. %s  [%s, level %s]" % (k, n.room_name, n.room_id, n.level))
        label = n.label if len(n.label) <= 90 else n.label[:87] + "..."
        print("   #%d %-9s %-8s %-40s (%.2f, %.2f)" % (n.rank, n.kind, n.node_id, label, n.x, n.y))
    if res.reasoning:
        print("reasoning: %s" % res.reasoning)
    notes = list(res.notes or [])
    if res.message and res.message not in notes:
        notes.insert(0, res.message)
    for n in notes:
        print("note: %s" % n)
