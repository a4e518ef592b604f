"""``osmag enrich MAP --instances FILE [--keyframes FILE] ...``: the offline enrichment pipeline.

See docs/enrichment.md."""
import json
import logging
import math
import os
import sys

from .instances import DEFAULT_STRUCTURAL, InstanceFilter
from ..cli.numbers import finite_float, max_mb, number_in
from ..cli.outputs import refuse_inputs

log = logging.getLogger("osmag_llm.enrichment")


def add_parser(sub) -> None:
    sp = sub.add_parser("enrich", help="add object / viewpoint nodes and room descriptions from a scan (offline)",
                        description="Enrich a map from a scan: 3D instances -> object nodes, keyframes + a VLM -> "
                                    "viewpoint nodes, rooms -> descriptions; see docs/enrichment.md.  Writes "
                                    "MAP.enriched.osm (or --out), never the input unless --in-place.")
    sp.add_argument("map", help="osmAG / semantic-osmAG .osm file")
    sp.add_argument("--instances", help="3D instances JSON (LabelMaker / Mask3D export)")
    sp.add_argument("--keyframes", help="keyframes JSON or CSV (camera poses + image files)")
    g = sp.add_argument_group("scan -> osmag frame")
    g.add_argument("--transform", help="x,y,yaw[,scale] (m, m, rad): p_osmag = R(yaw) p_scan + (x, y) (default 0,0,0)")
    g.add_argument("--transform-pairs", help="estimate the transform from 'scan_x scan_y osmag_x osmag_y' lines")
    g.add_argument("--z-offset", type=finite_float, default=0.0, help="added to scan z (m)")
    g.add_argument("--floor-heights", help="LEVEL=Z,... floor height of each level (picks the level from z)")
    g = sp.add_argument_group("instances")
    g.add_argument("--min-score", type=number_in(0.0, 1.0), default=0.5, help="0..1, lowest instance score kept "
                   "(default 0.5)")
    g.add_argument("--min-size", type=number_in(0.0), default=0.03, help="m, largest extent (default 0.03)")
    g.add_argument("--max-size", type=number_in(0.0), default=6.0, help="m, largest extent; 0 = no limit (default 6)")
    g.add_argument("--merge-radius", type=number_in(0.0), default=0.5, help="m, same-label merge radius; 0 = off")
    g.add_argument("--structural", default=",".join(DEFAULT_STRUCTURAL),
                   help="labels dropped as structure (comma-separated; default %(default)s)")
    g.add_argument("--source", default="mask3d", help="semantic_osmAG:source of object nodes (default mask3d)")
    g = sp.add_argument_group("viewpoints and descriptions")
    g.add_argument("--kf-min-dist", type=number_in(0.0), default=0.5, help="m between kept keyframes of one heading")
    g.add_argument("--kf-min-angle", type=number_in(0.0, 360.0), default=30.0,
                   help="deg between kept keyframes at one spot")
    g.add_argument("--vlm", choices=("none", "openai"), default="none", help="viewpoint answers (default none)")
    g.add_argument("--llm", choices=("none", "openai"), help="room descriptions (default: as --vlm; none = offline)")
    g.add_argument("--describe", choices=("touched", "missing", "all", "none"), default="touched",
                   help="rooms to describe: that got nodes (default), without a description, all, none")
    g.add_argument("--base-url", default="http://localhost:8000/v1", help="OpenAI-compatible server")
    g.add_argument("--model", default="gpt-4o-mini", help="LLM model (descriptions)")
    g.add_argument("--vlm-model", help="VLM model (default: --model)")
    g.add_argument("--api-key-env", default="OPENAI_API_KEY", help="environment variable holding the API key")
    g.add_argument("--timeout", type=number_in(0.001, 3600.0), default=60.0, help="s per request")
    g.add_argument("--retries", type=int, default=2, help="retries on timeouts / 5xx")
    g.add_argument("--prompt-dir", help="prompt templates (default config/prompts)")
    g = sp.add_argument_group("output")
    g.add_argument("--out", help="output map (default MAP with .enriched.osm)")
    g.add_argument("--in-place", action="store_true", help="overwrite MAP (atomically)")
    g.add_argument("--dry-run", action="store_true", help="do everything but write")
    g.add_argument("--json", action="store_true", help="print the report as JSON")
    g.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    sp.add_argument("--max-mb", type=max_mb, default=200.0, help="refuse map files larger than this (default 200)")
    sp.set_defaults(fn=cmd_enrich)


def output_path(map_path: str, out, in_place: bool) -> str:
    if in_place:
        if out and os.path.abspath(out) != os.path.abspath(map_path):
            raise ValueError("--in-place and --out %s: give one of them" % out)
        return map_path
    if not out:
        stem = map_path[:-4] if map_path.lower().endswith(".osm") else map_path
        out = stem + ".enriched.osm"
    if os.path.abspath(out) == os.path.abspath(map_path) or (
            os.path.exists(out) and os.path.samefile(out, map_path)):
        raise ValueError("refusing to overwrite the input map %s: pass --in-place to do that" % map_path)
    return out


def _chat(args, model: str):
    from ..llm import ChatConfig, OpenAIChat
    return OpenAIChat(ChatConfig(base_url=args.base_url, model=model, api_key_env=args.api_key_env,
                                 timeout_s=args.timeout, max_retries=args.retries, response_format="text"))


def cmd_enrich(args) -> int:
    from ..llm.venv import add_workspace_venv
    add_workspace_venv()      # `osmag` runs with the system python: make .ws/venv's packages (openai) importable
    from ..map import load_map
    from ..map.xml_io import output_problem
    from .instances import read_instances
    from .pipeline import QUIET_SKIPS, EnrichOptions, enrich, write_result
    from .prompts import OBSERVED_OBJECTS, ROOM_DESCRIPTION, load_prompt
    from .room_summary import LlmSummarizer, OfflineSummarizer
    from .scan_alignment import ScanAlignment, parse_floor_heights, parse_transform, read_pairs, transform_from_pairs
    from .viewpoints import OpenAIVlm, read_keyframes

    if not args.instances and not args.keyframes:
        raise ValueError("nothing to do: give --instances FILE and/or --keyframes FILE")
    if args.transform and args.transform_pairs:
        raise ValueError("give --transform or --transform-pairs, not both")
    quiet = args.quiet or args.json
    logging.basicConfig(level=logging.ERROR, format="%(levelname)s %(message)s")

    def say(msg: str) -> None:
        if not quiet:
            sys.stderr.write("osmag enrich: %s\n" % msg)
            sys.stderr.flush()

    out = output_path(args.map, args.out, args.in_place)
    inputs = {"--instances file": args.instances, "--keyframes file": args.keyframes,
              "--transform-pairs file": args.transform_pairs}
    refuse_inputs({"--out": out}, inputs)
    problem = output_problem(out)
    if problem and not args.dry_run:      # checked before the work, not found by the write after it
        raise ValueError("--out %s: %s" % (out, problem))
    al = ScanAlignment(z_offset=args.z_offset)
    if args.transform:
        al.transform = parse_transform(args.transform)
    elif args.transform_pairs:
        al.transform, res = transform_from_pairs(read_pairs(args.transform_pairs))
        say("transform from %d pairs: x %.4f y %.4f yaw %.6f rad; max residual %.3f m"
            % (len(res), al.transform.x, al.transform.y, al.transform.yaw, max(res)))
    if args.floor_heights:
        al.floor_heights = parse_floor_heights(args.floor_heights)
    flt = InstanceFilter(min_score=args.min_score, min_size_m=args.min_size, max_size_m=args.max_size,
                         merge_radius_m=args.merge_radius,
                         structural=tuple(s.strip() for s in args.structural.split(",") if s.strip()))
    opts = EnrichOptions(filter=flt, kf_min_dist_m=args.kf_min_dist, kf_min_angle_rad=math.radians(args.kf_min_angle),
                         describe=args.describe, source=args.source)

    m = load_map(args.map, max_bytes=int(args.max_mb * 1024 * 1024))
    instances = read_instances(args.instances) if args.instances else []
    refuse_inputs({"--out": out}, {"point cloud of instance %s" % i.instance_id: i.points_file for i in instances})
    keyframes = read_keyframes(args.keyframes) if args.keyframes else []
    vlm = None
    if args.vlm == "openai" and keyframes:
        vlm = OpenAIVlm(_chat(args, args.vlm_model or args.model), load_prompt(OBSERVED_OBJECTS, args.prompt_dir))
    llm = args.llm or args.vlm
    summarizer = OfflineSummarizer()
    if llm == "openai" and args.describe != "none":
        summarizer = LlmSummarizer(_chat(args, args.model), load_prompt(ROOM_DESCRIPTION, args.prompt_dir))

    rep = enrich(m, instances, keyframes, al, vlm=vlm, summarizer=summarizer, opts=opts, progress=say)
    for s in rep.skipped:
        if s.code not in QUIET_SKIPS:
            say("warning: skipped %s" % s)
    for w in rep.warnings:
        say("warning: %s" % w)
    write_result(m, out, dry_run=args.dry_run)
    rep.out_path, rep.dry_run = out, args.dry_run
    if args.json:
        print(json.dumps(rep.to_dict(), indent=1))
    else:
        for line in rep.summary_lines():
            print(line)
    return 0
