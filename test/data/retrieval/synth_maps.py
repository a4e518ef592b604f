#!/usr/bin/env python3
"""Synthetic semantic-osmAG maps for the retrieval tests and benchmark (deterministic; stdlib only).

    python3 test/data/retrieval/synth_maps.py          # rewrite small_home.osm (+ its queries) beside this file

``small_home()``: a 3-level house (levels -1, 0, 1) whose rooms carry **no usage tags** (types must be inferred from
names, descriptions and contents), one room known only by its description, and its own ground-truth queries
(``small_home_queries.json``, same format as maps/demo_building_queries.json).  It was written after the offline
retriever was tuned on the demo map, as an independent check.

``large_building(n_nodes)``: a generated office building with about ``n_nodes`` semantic nodes (70 % objects,
30 % viewpoints with 10-item lists) for the benchmark.
"""
import json
import math
import os
import random
from typing import Dict, List, Optional, Tuple
from xml.sax.saxutils import quoteattr

LAT0, LON0 = 31.0, 121.0
M_PER_DEG_LAT = 111320.0


def _ll(x: float, y: float) -> Tuple[float, float]:
    return (LAT0 + y / M_PER_DEG_LAT, LON0 + x / (M_PER_DEG_LAT * math.cos(math.radians(LAT0))))


class OsmWriter:
    def __init__(self):
        self.nodes = []  # type: List[str]
        self.ways = []  # type: List[str]
        self.nid = -1000
        self.wid = -100000

    def node(self, x: float, y: float, tags: Optional[Dict[str, str]] = None) -> int:
        self.nid -= 1
        lat, lon = _ll(x, y)
        t = tags or {}
        head = "  <node id='%d' action='modify' visible='true' lat='%.11f' lon='%.11f'" % (self.nid, lat, lon)
        if not t:
            self.nodes.append(head + " />")
        else:
            body = "".join("    <tag k=%s v=%s />\n" % (quoteattr(k), quoteattr(v)) for k, v in t.items())
            self.nodes.append(head + ">\n" + body + "  </node>")
        return self.nid

    def area(self, x0: float, y0: float, x1: float, y1: float, tags: Dict[str, str]) -> None:
        ids = [self.node(x0, y0), self.node(x1, y0), self.node(x1, y1), self.node(x0, y1)]
        self.wid -= 1
        nds = "".join("    <nd ref='%d' />\n" % i for i in ids + ids[:1])
        body = "".join("    <tag k=%s v=%s />\n" % (quoteattr(k), quoteattr(v)) for k, v in tags.items())
        self.ways.append("  <way id='%d' action='modify' visible='true'>\n%s%s  </way>" % (self.wid, nds, body))

    def text(self) -> str:
        return ("<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='JOSM'>\n"
                + "\n".join(self.nodes + self.ways) + "\n</osm>\n")


def build(levels: List[Tuple[str, List[dict]]], building: str = "building", room_w: float = 6.0,
          room_h: float = 5.0, per_row: int = 4) -> str:
    """``levels``: [(level, [room dict: name, description?, usage?, objects: [...], views: [[...], ...]])]."""
    w = OsmWriter()
    w.node(-3.0, -3.0, {"name": "root"})
    nmax = max(len(r) for _, r in levels)
    rows = (nmax + per_row - 1) // per_row
    W, H = per_row * room_w, rows * room_h
    lv_all = ";".join(lv for lv, _ in levels)
    w.area(0, 0, W, H, {"osmAG:type": "area", "osmAG:areaType": "structure", "name": building, "level": lv_all})
    for lv, rooms in levels:
        fname = "floor_%s" % lv
        w.area(0, 0, W, H, {"osmAG:type": "area", "osmAG:areaType": "structure", "name": fname, "level": lv,
                            "osmAG:parent": building})
        for k, r in enumerate(rooms):
            cx, cy = (k % per_row) * room_w, (k // per_row) * room_h
            tags = {"osmAG:type": "area", "osmAG:areaType": "room", "name": r["name"], "level": lv,
                    "osmAG:parent": fname}
            if r.get("usage"):
                tags["osmAG:area_usage"] = r["usage"]
            if r.get("description"):
                tags["semantic_osmAG:description"] = r["description"]
            w.area(cx, cy, cx + room_w, cy + room_h, tags)
            objs = r.get("objects", [])
            views = r.get("views", [])
            n = len(objs) + len(views)
            for j, o in enumerate(objs + views):
                px = cx + 0.5 + (room_w - 1.0) * ((j % 5) + 0.5) / 5.0
                py = cy + 0.5 + (room_h - 1.0) * ((j // 5) + 0.5) / max(1.0, float((n + 4) // 5))
                t = {"level": lv, "osmAG:parent": r["name"]}
                if j < len(objs):
                    t["semantic_osmAG:object_name"] = o
                else:
                    t["semantic_osmAG:observed_object"] = ", ".join(o)
                w.node(px, py, t)
    return w.text()


SMALL_HOME = [
    ("-1", [
        {"name": "Garage", "description": "A garage with a parked car, bicycles on the wall and a workbench.",
         "objects": ["car", "bicycle", "toolbox", "lawn mower", "workbench"],
         "views": [["car", "bicycle helmet", "garden hose", "paint cans", "extension ladder", "snow shovel"]]},
        {"name": "Laundry", "description": "A laundry room with a washing machine and a dryer.",
         "objects": ["washing machine", "dryer", "ironing board"],
         "views": [["washing machine", "detergent", "laundry basket", "clothespins", "drying rack"]]},
    ]),
    ("0", [
        {"name": "Kitchen", "description": "An open kitchen with a stove and an oven; the family cooks here.",
         "objects": ["fridge", "stove", "oven", "sink", "kettle"],
         "views": [["cutting board", "knife block", "spice rack", "toaster", "fruit bowl", "dish towel"]]},
        {"name": "Living room", "description": "A bright living room with a sofa in front of the TV and a piano.",
         "objects": ["sofa", "TV", "bookshelf", "piano", "coffee table"],
         "views": [["sofa", "cushions", "remote control", "floor lamp", "family photos", "rug"]]},
        {"name": "Hall", "description": "The entrance hall by the front door.",
         "objects": ["shoe rack", "coat hanger", "mirror"]},
        {"name": "Bathroom", "description": "A small bathroom with a shower.",
         "objects": ["toilet", "shower", "sink"]},
    ]),
    ("1", [
        {"name": "Bedroom 1", "description": "The main bedroom with a double bed and a wardrobe.",
         "objects": ["bed", "wardrobe", "nightstand"],
         "views": [["bed", "pillows", "bedside lamp", "alarm clock", "slippers", "curtains"]]},
        {"name": "Bedroom 2", "description": "A child's bedroom with a single bed, a desk and toys.",
         "objects": ["bed", "desk", "chair", "toy box"]},
        {"name": "Study", "description": "A quiet study with a computer desk and shelves of books.",
         "objects": ["desk", "computer", "printer", "office chair"]},
        {"name": "Bathroom upstairs", "description": "A bathroom with a bathtub.",
         "objects": ["bathtub", "sink", "toilet"]},
        {"name": "Closet", "description": "A small windowless closet with shelves of blankets and old suitcases."},
    ]),
]

SMALL_HOME_QUERIES = [
    {"query": "piano", "kind": "static", "object": "piano", "rooms": ["Living room"]},
    {"query": "where is the washing machine?", "kind": "static", "object": "washing machine", "rooms": ["Laundry"]},
    {"query": "lawn mower", "kind": "static", "object": "lawn mower", "rooms": ["Garage"]},
    {"query": "bathtub", "kind": "static", "object": "bathtub", "rooms": ["Bathroom upstairs"]},
    {"query": "find the wardrobe", "kind": "static", "object": "wardrobe", "rooms": ["Bedroom 1"]},
    {"query": "oven", "kind": "static", "object": "oven", "rooms": ["Kitchen"]},
    {"query": "shoe rack", "kind": "static", "object": "shoe rack", "rooms": ["Hall"]},
    {"query": "printer", "kind": "static", "object": "printer", "rooms": ["Study"]},
    {"query": "toy box", "kind": "static", "object": "toy box", "rooms": ["Bedroom 2"]},
    {"query": "shower", "kind": "static", "object": "shower", "rooms": ["Bathroom"]},
    {"query": "sink in the bathroom on level 1", "kind": "constrained", "object": "sink",
     "rooms": ["Bathroom upstairs"], "level": "1"},
    {"query": "toilet on the ground floor", "kind": "constrained", "object": "toilet", "rooms": ["Bathroom"],
     "level": "0"},
    {"query": "bed in bedroom 2", "kind": "constrained", "object": "bed", "rooms": ["Bedroom 2"], "level": "1"},
    {"query": "desk in the study", "kind": "constrained", "object": "desk", "rooms": ["Study"], "level": "1"},
    {"query": "sink on floor 0", "kind": "constrained", "object": "sink", "rooms": ["Kitchen", "Bathroom"],
     "level": "0"},
    {"query": "alarm clock", "kind": "viewpoint_only", "object": "alarm clock", "rooms": ["Bedroom 1"]},
    {"query": "detergent", "kind": "viewpoint_only", "object": "detergent", "rooms": ["Laundry"]},
    {"query": "toaster", "kind": "viewpoint_only", "object": "toaster", "rooms": ["Kitchen"]},
    {"query": "garden hose", "kind": "viewpoint_only", "object": "garden hose", "rooms": ["Garage"]},
    {"query": "frying pan", "kind": "unmapped", "object": "frying pan", "rooms": ["Kitchen"]},
    {"query": "shampoo", "kind": "unmapped", "object": "shampoo", "rooms": ["Bathroom", "Bathroom upstairs"]},
    {"query": "suitcase", "kind": "unmapped", "object": "suitcase", "rooms": ["Closet"]},
    {"query": "screwdriver", "kind": "unmapped", "object": "screwdriver", "rooms": ["Garage"]},
    {"query": "teddy bear", "kind": "unmapped", "object": "teddy bear", "rooms": ["Bedroom 2", "Bedroom 1"]},
]


def small_home() -> str:
    return build(SMALL_HOME, building="home", room_w=5.0, room_h=4.0, per_row=3)


ROOM_CATALOGUE = [
    ("office", "office", "An office with desks and computers.",
     ["desk", "monitor", "office chair", "bookshelf", "filing cabinet", "desk lamp", "printer", "whiteboard"],
     ["keyboard", "mouse", "stapler", "notebook", "pen holder", "coffee mug", "headphones", "sticky notes",
      "laptop", "phone charger", "binder", "calendar"]),
    ("kitchen", "kitchen", "A staff kitchen with appliances.",
     ["fridge", "microwave", "sink", "kettle", "coffee machine", "dining table", "chair", "dish rack"],
     ["plates", "mugs", "spoons", "toaster", "paper towels", "trash can", "fruit bowl", "tea bags", "sugar jar",
      "cutting board", "water filter", "spice jars"]),
    ("meeting room", "meeting_room", "A meeting room with a conference table.",
     ["conference table", "chair", "projector", "projector screen", "whiteboard", "TV"],
     ["markers", "eraser", "speakerphone", "HDMI cable", "notepads", "water bottles", "laptop", "wall clock",
      "video camera", "remote control", "flip chart", "pens"]),
    ("lab", "lab", "A lab with workbenches and instruments.",
     ["workbench", "oscilloscope", "soldering station", "robot arm", "3D printer", "toolbox", "power supply"],
     ["multimeter", "screwdriver", "pliers", "cables", "breadboard", "filament", "safety goggles", "wire spools",
      "sensors", "battery packs", "laptop", "calipers"]),
    ("storage", "storage", "A storage room with shelves.",
     ["shelf", "cardboard box", "vacuum cleaner", "ladder", "trolley"],
     ["mop", "bucket", "broom", "paper rolls", "cleaning spray", "light bulbs", "extension cord", "spare chairs",
      "packing tape", "storage bins", "step stool", "toolbox"]),
    ("restroom", "restroom", "A restroom with toilets and sinks.",
     ["toilet", "sink", "hand dryer", "mirror", "paper towel dispenser"],
     ["soap dispenser", "trash bin", "toilet paper", "tiles", "faucet", "air freshener", "wall hook", "mirror",
      "door lock", "sign", "baby changing table", "light switch"]),
]


def large_building(n_nodes: int = 1000, seed: int = 7, levels: int = 4) -> str:
    rng = random.Random(seed)
    per_room = 10
    n_rooms = max(1, n_nodes // per_room)
    per_level = (n_rooms + levels - 1) // levels
    lv_rooms = []
    k = 0
    for li in range(levels):
        rooms = []
        for j in range(per_level):
            if k >= n_rooms:
                break
            base, usage, desc, objs, items = ROOM_CATALOGUE[k % len(ROOM_CATALOGUE)]
            n_obj = 7
            n_view = per_room - n_obj
            rooms.append({"name": "%s %d%02d" % (base, li, j), "usage": usage, "description": desc,
                          "objects": [rng.choice(objs) for _ in range(n_obj)],
                          "views": [rng.sample(items, 10) for _ in range(n_view)]})
            k += 1
        lv_rooms.append((str(li), rooms))
    return build(lv_rooms, building="generated_building", room_w=8.0, room_h=6.0, per_row=8)


def main() -> None:
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "small_home.osm"), "w", encoding="utf-8") as f:
        f.write(small_home())
    with open(os.path.join(here, "small_home_queries.json"), "w", encoding="utf-8") as f:
        f.write("[\n" + ",\n".join("  " + json.dumps(q) for q in SMALL_HOME_QUERIES) + "\n]\n")
    print("wrote small_home.osm, small_home_queries.json")


if __name__ == "__main__":
    main()
