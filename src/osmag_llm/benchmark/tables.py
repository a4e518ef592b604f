"""The generator's own room types and vocabularies (data written for the benchmark generator).

Independence: nothing here is imported from, copied from or derived from ``osmag_llm.retrieval`` (its room-type
table), and the retriever never reads this module (test/python/test_benchmark.py checks both directions).  The
tables describe what a plausible building holds, not what any retriever expects.

ROOM_TYPES: name -> spec with
* ``weight``: relative frequency among rooms whose size fits;
* ``min_m2`` / ``max_m2``: the room sizes the type is drawn for;
* ``objects``: (label, probability that a room of the type holds one, maximum count, height of its centre or None
  for "on the floor": the simulator's box size decides);
* ``small``: things only a camera would notice (they appear in viewpoint lists, never as object nodes);
* ``unmapped``: things that are in such rooms in reality but were never mapped.
Corridors, stairs and elevators are recognised from the map (usage tag, name, shape), not drawn.
"""

ROOM_TYPES = {
    "office": {
        "weight": 10.0, "min_m2": 6.0, "max_m2": 45.0,
        "objects": [("desk", 0.95, 3, None), ("office chair", 0.9, 3, None), ("monitor", 0.8, 3, 1.0),
                    ("bookshelf", 0.5, 1, None), ("filing cabinet", 0.4, 1, None), ("whiteboard", 0.3, 1, 1.3),
                    ("printer", 0.15, 1, 0.9), ("potted plant", 0.3, 1, None), ("coat rack", 0.25, 1, None),
                    ("desk lamp", 0.4, 2, 0.9)],
        "small": ["coffee mug", "stapler", "notebook", "headphones", "keyboard", "phone charger", "pen holder"],
        "unmapped": ["yoga mat", "guitar case", "electric fan"],
    },
    "open office": {
        "weight": 3.0, "min_m2": 45.0, "max_m2": 1e9,
        "objects": [("desk", 1.0, 6, None), ("office chair", 1.0, 6, None), ("monitor", 0.9, 6, 1.0),
                    ("printer", 0.5, 1, 0.9), ("water dispenser", 0.3, 1, None), ("potted plant", 0.5, 2, None),
                    ("whiteboard", 0.4, 1, 1.3), ("filing cabinet", 0.5, 2, None), ("paper shredder", 0.2, 1, None)],
        "small": ["coffee mug", "stapler", "keyboard", "headphones", "desk organizer", "phone charger"],
        "unmapped": ["electric fan", "space heater", "umbrella stand"],
    },
    "meeting room": {
        "weight": 3.0, "min_m2": 10.0, "max_m2": 80.0,
        "objects": [("conference table", 1.0, 1, None), ("chair", 0.9, 4, None), ("whiteboard", 0.8, 1, 1.3),
                    ("projector", 0.6, 1, 2.2), ("television", 0.4, 1, 1.4), ("conference phone", 0.4, 1, 0.8)],
        "small": ["whiteboard marker", "laser pointer", "hdmi cable", "remote control", "notepad"],
        "unmapped": ["flip chart", "podium microphone"],
    },
    "kitchen": {
        "weight": 1.5, "min_m2": 6.0, "max_m2": 50.0,
        "objects": [("fridge", 0.95, 1, None), ("microwave", 0.9, 1, 1.0), ("sink", 0.9, 1, 0.9),
                    ("coffee machine", 0.7, 1, 1.0), ("kettle", 0.6, 1, 1.0), ("dining table", 0.5, 1, None),
                    ("dishwasher", 0.4, 1, None), ("trash bin", 0.7, 2, None), ("toaster", 0.3, 1, 1.0)],
        "small": ["coffee mug", "dish soap", "paper towels", "lunch box", "fruit bowl", "tea box"],
        "unmapped": ["rice cooker", "blender", "popcorn maker"],
    },
    "pantry": {
        "weight": 0.7, "min_m2": 3.0, "max_m2": 15.0,
        "objects": [("storage shelf", 0.9, 2, None), ("water cooler", 0.5, 1, None), ("chest freezer", 0.4, 1, None),
                    ("vending machine", 0.3, 1, None)],
        "small": ["snack box", "bottled water", "cereal box"],
        "unmapped": ["gas canister", "food scale"],
    },
    "restroom": {
        "weight": 1.2, "min_m2": 3.0, "max_m2": 30.0,
        "objects": [("toilet", 0.9, 3, None), ("sink", 0.9, 2, 0.9), ("hand dryer", 0.6, 1, 1.2),
                    ("mirror", 0.7, 1, 1.5), ("trash bin", 0.6, 1, None)],
        "small": ["soap dispenser", "toilet paper", "paper towels"],
        "unmapped": ["mop bucket", "air freshener"],
    },
    "storage room": {
        "weight": 1.5, "min_m2": 2.0, "max_m2": 25.0,
        "objects": [("storage shelf", 0.9, 3, None), ("cardboard box", 0.8, 4, None), ("ladder", 0.4, 1, None),
                    ("vacuum cleaner", 0.4, 1, None), ("toolbox", 0.4, 1, 0.5), ("filing cabinet", 0.3, 1, None)],
        "small": ["extension cord", "duct tape", "light bulbs", "spare cables"],
        "unmapped": ["christmas tree", "folding table", "sleeping bag"],
    },
    "copy room": {
        "weight": 0.8, "min_m2": 4.0, "max_m2": 20.0,
        "objects": [("photocopier", 0.95, 1, None), ("printer", 0.7, 2, 0.9), ("paper shredder", 0.5, 1, None),
                    ("storage shelf", 0.5, 1, None), ("trash bin", 0.4, 1, None)],
        "small": ["paper ream", "toner cartridge", "envelopes", "stapler"],
        "unmapped": ["laminator", "binding machine"],
    },
    "robotics lab": {
        "weight": 1.5, "min_m2": 20.0, "max_m2": 1e9,
        "objects": [("workbench", 1.0, 2, None), ("robot arm", 0.7, 2, 0.9), ("mobile robot", 0.6, 2, None),
                    ("oscilloscope", 0.6, 1, 1.0), ("3d printer", 0.5, 1, 1.0), ("soldering station", 0.5, 1, 1.0),
                    ("desk", 0.8, 3, None), ("monitor", 0.7, 3, 1.0), ("toolbox", 0.5, 1, 0.9),
                    ("storage shelf", 0.6, 2, None)],
        "small": ["screwdriver", "multimeter", "usb cable", "battery pack", "safety goggles", "lidar sensor"],
        "unmapped": ["drone", "robot dog", "laser cutter"],
    },
    "electronics lab": {
        "weight": 1.0, "min_m2": 15.0, "max_m2": 1e9,
        "objects": [("workbench", 1.0, 3, None), ("oscilloscope", 0.8, 2, 1.0), ("power supply", 0.7, 2, 1.0),
                    ("soldering station", 0.7, 2, 1.0), ("office chair", 0.7, 3, None), ("monitor", 0.6, 2, 1.0),
                    ("component cabinet", 0.6, 1, None)],
        "small": ["multimeter", "breadboard", "wire stripper", "soldering wire", "tweezers"],
        "unmapped": ["signal generator", "microscope"],
    },
    "server room": {
        "weight": 0.5, "min_m2": 5.0, "max_m2": 40.0,
        "objects": [("server rack", 1.0, 4, None), ("air conditioner", 0.6, 1, 2.0), ("ups battery", 0.5, 1, None),
                    ("fire extinguisher", 0.6, 1, None)],
        "small": ["network cable", "label printer", "hard drive"],
        "unmapped": ["cable reel", "crash cart"],
    },
    "lounge": {
        "weight": 1.0, "min_m2": 12.0, "max_m2": 1e9,
        "objects": [("sofa", 0.95, 2, None), ("armchair", 0.6, 2, None), ("coffee table", 0.8, 1, None),
                    ("television", 0.5, 1, 1.4), ("bookshelf", 0.4, 1, None), ("potted plant", 0.6, 2, None),
                    ("magazine rack", 0.3, 1, None)],
        "small": ["cushion", "board game", "remote control", "magazine", "blanket"],
        "unmapped": ["foosball table", "bean bag", "dartboard"],
    },
    "seminar room": {
        "weight": 1.0, "min_m2": 35.0, "max_m2": 1e9,
        "objects": [("lectern", 0.9, 1, None), ("chair", 1.0, 8, None), ("projector", 0.9, 1, 2.2),
                    ("projector screen", 0.8, 1, 1.6), ("whiteboard", 0.6, 1, 1.3), ("table", 0.7, 3, None)],
        "small": ["microphone", "laser pointer", "whiteboard marker", "hdmi cable"],
        "unmapped": ["document camera", "tripod"],
    },
    "library": {
        "weight": 0.5, "min_m2": 25.0, "max_m2": 1e9,
        "objects": [("bookshelf", 1.0, 6, None), ("reading table", 0.9, 2, None), ("chair", 0.9, 4, None),
                    ("desk lamp", 0.5, 2, 0.9), ("globe", 0.3, 1, 0.9)],
        "small": ["book", "reading glasses", "bookmark"],
        "unmapped": ["book cart", "typewriter"],
    },
    "workshop": {
        "weight": 0.6, "min_m2": 15.0, "max_m2": 1e9,
        "objects": [("workbench", 1.0, 2, None), ("drill press", 0.6, 1, None), ("tool cabinet", 0.8, 1, None),
                    ("ladder", 0.5, 1, None), ("band saw", 0.4, 1, None), ("welding table", 0.3, 1, None)],
        "small": ["hammer", "tape measure", "work gloves", "wrench", "screwdriver"],
        "unmapped": ["air compressor", "wheelbarrow"],
    },
    "reception": {
        "weight": 0.3, "min_m2": 15.0, "max_m2": 1e9,
        "objects": [("reception desk", 1.0, 1, None), ("chair", 0.7, 3, None), ("potted plant", 0.7, 2, None),
                    ("sofa", 0.4, 1, None), ("information board", 0.5, 1, 1.4)],
        "small": ["visitor badge", "brochure", "guest book"],
        "unmapped": ["luggage trolley", "umbrella stand"],
    },
}

#: objects of the types recognised from the map (no "small" things, no unmapped ones)
STRUCTURE_TYPES = {
    "corridor": [("fire extinguisher", 0.5, 1, None), ("vending machine", 0.12, 1, None),
                 ("bench", 0.2, 1, None), ("notice board", 0.25, 1, 1.4), ("trash bin", 0.3, 1, None)],
    "stairs": [],
    "elevator": [],
}

#: name / usage words that make an area a corridor, stairs or an elevator (lower-case, whole words or prefixes)
NAME_HINTS = {
    "corridor": ["corridor", "cor", "hall", "hallway", "passage", "gang", "lobby"],
    "stairs": ["stairs", "stair", "staircase", "st", "steps"],
    "elevator": ["elevator", "lift", "el", "elev"],
}

#: an area at most this wide (m), this many times as long and this large is a corridor (width and length of the
#: rectangle with the area's area and perimeter)
CORRIDOR_MAX_WIDTH_M = 3.0
CORRIDOR_MIN_ASPECT = 3.5
CORRIDOR_MIN_AREA_M2 = 10.0

#: what the simulator's box height is unknown for: centre heights of small things (m)
SMALL_Z = 0.85

#: distinctive things that exist once in a building and get moved around: (label, room types they start in)
MOVABLE = [
    ("wheelchair", ("reception", "lounge", "office", "corridor")),
    ("hand truck", ("storage room", "workshop", "corridor")),
    ("stepladder", ("storage room", "workshop", "copy room")),
    ("av trolley", ("seminar room", "meeting room", "storage room")),
    ("folding bicycle", ("office", "open office", "corridor")),
    ("suitcase", ("office", "open office", "reception")),
    ("first aid kit", ("kitchen", "reception", "workshop", "corridor")),
    ("standing fan", ("office", "open office", "meeting room")),
    ("tool trolley", ("robotics lab", "electronics lab", "workshop")),
    ("camera rig", ("robotics lab", "seminar room", "meeting room")),
    ("fire blanket", ("kitchen", "workshop")),
    ("cleaning cart", ("restroom", "storage room")),
    ("ukulele", ("lounge", "office")),
    ("floor scrubber", ("storage room", "corridor")),
    ("baby stroller", ("lounge", "reception", "office")),
    ("easel", ("meeting room", "seminar room", "open office")),
    ("robot vacuum", ("lounge", "open office", "office")),
    ("sun parasol", ("reception", "lounge", "storage room")),
    ("delivery box", ("reception", "copy room", "corridor")),
    ("catering trolley", ("kitchen", "pantry")),
]
