"""Room-type prototypes: what kinds of rooms exist and what is typically found in them (common-sense priors).

Used by the offline retriever to (1) infer each room's type from its usage tag, name, description and contents, and
(2) score how plausible an object is in a room type, so an object that is not in the map ("where is the ...?")
goes to rooms where such things usually are, instead of to a room with a look-alike name.

Each entry: ``synonyms`` (words/phrases that name the type in ``osmAG:area_usage``, area names and queries) and
``typical`` (short phrases of things and activities typical for the type; generic categories, not an inventory of
any map).  The phrases are embedded once per model and cached with the map embeddings.  Edit freely; the table's
hash is part of the cache key.
"""
import hashlib
import json
from typing import Dict, List

ROOM_TYPES = {
    "kitchen": {
        "synonyms": ["kitchen", "kitchenette", "tea room", "break room kitchen", "cafeteria", "canteen"],
        "typical": ["kitchen utensils and cookware", "cooking and baking tools", "pots, pans and baking trays",
                    "plates, bowls, cups and glasses", "cutlery, knives, forks and spoons", "kitchen appliances",
                    "food, drinks and groceries", "dish soap, sponges and tea towels", "coffee and tea supplies",
                    "preparing meals and washing dishes"],
    },
    "pantry": {
        "synonyms": ["pantry", "larder", "food storage"],
        "typical": ["canned food and dry goods", "snacks, cereal and pasta", "bottled drinks",
                    "spare kitchen supplies", "shelves of food"],
    },
    "dining room": {
        "synonyms": ["dining room", "dining area", "mess hall"],
        "typical": ["dining table and chairs", "plates, glasses and cutlery", "table cloth and napkins",
                    "eating meals together"],
    },
    "restroom": {
        "synonyms": ["restroom", "toilet", "toilets", "wc", "washroom", "bathroom", "lavatory", "men's room",
                     "women's room"],
        "typical": ["toilets and urinals", "washbasin and mirror", "hand washing and drying", "toilet paper rolls",
                    "hygiene and cleaning products", "towels", "personal care items"],
    },
    "office": {
        "synonyms": ["office", "open office", "workspace", "cubicle", "study room"],
        "typical": ["desk, computer and office chair", "stationery, pens and notebooks", "paperwork and folders",
                    "books and binders", "computer accessories and cables", "personal belongings of employees",
                    "phone, headset and charger"],
    },
    "meeting room": {
        "synonyms": ["meeting room", "conference room", "boardroom", "meeting_room", "huddle room"],
        "typical": ["conference table and chairs", "presentation equipment", "projector, screen and whiteboard",
                    "video conferencing equipment", "markers and notepads", "meetings and presentations"],
    },
    "seminar room": {
        "synonyms": ["seminar room", "classroom", "lecture hall", "lecture room", "auditorium", "training room"],
        "typical": ["rows of chairs facing a screen", "lectern and microphone", "projector and presentation tools",
                    "teaching and lectures", "whiteboard and markers"],
    },
    "lounge": {
        "synonyms": ["lounge", "living room", "common room", "break room", "rest area", "sitting room",
                     "family room"],
        "typical": ["sofa, armchairs and cushions", "blankets and soft furnishings", "television and remote",
                    "magazines and board games", "relaxing and taking a break", "coffee table", "decorations"],
    },
    "bedroom": {
        "synonyms": ["bedroom", "dormitory", "guest room", "sleeping room"],
        "typical": ["bed, bedding and pillows", "wardrobe and clothes", "nightstand and lamp", "sleeping"],
    },
    "lobby": {
        "synonyms": ["lobby", "entrance", "entrance hall", "reception", "foyer", "hall"],
        "typical": ["reception desk and visitors", "waiting area with benches", "building information and signs",
                    "coats and umbrellas", "safety and emergency equipment", "mail and deliveries"],
    },
    "corridor": {
        "synonyms": ["corridor", "hallway", "hall way", "passage", "aisle"],
        "typical": ["fire safety equipment", "vending machines and water fountains", "signs and notice boards",
                    "walking between rooms"],
    },
    "storage": {
        "synonyms": ["storage", "storage room", "store room", "storeroom", "closet", "supply room", "depot",
                     "janitor closet", "utility room"],
        "typical": ["boxes and spare supplies", "cleaning equipment", "tools and ladders", "office supplies in bulk",
                    "spare furniture and equipment", "cables, spare parts and consumables", "archived documents"],
    },
    "copy room": {
        "synonyms": ["copy room", "print room", "printing room", "mail room", "copy_room"],
        "typical": ["photocopier and printers", "paper, toner and printing supplies", "stationery and envelopes",
                    "office supplies", "binding, cutting and stapling documents"],
    },
    "lab": {
        "synonyms": ["lab", "laboratory", "robotics lab", "workshop", "makerspace", "electronics lab"],
        "typical": ["tools and hardware", "electronics and measuring instruments", "robots and sensors",
                    "workbench with spare parts", "cables, screws and components", "computers for experiments",
                    "safety equipment for experiments"],
    },
    "server room": {
        "synonyms": ["server room", "data center", "it room", "network room", "server_room"],
        "typical": ["server racks and network switches", "computer hardware and cables", "networking equipment",
                    "storage devices and backups", "IT spare parts"],
    },
    "library": {
        "synonyms": ["library", "reading room", "archive"],
        "typical": ["books and bookshelves", "reference books and encyclopedias", "reading and studying",
                    "magazines and journals", "quiet reading tables"],
    },
    "laundry": {
        "synonyms": ["laundry", "laundry room", "utility"],
        "typical": ["washing machine and dryer", "detergent and laundry baskets", "ironing board"],
    },
    "garage": {
        "synonyms": ["garage", "parking", "car park", "loading dock"],
        "typical": ["cars and bicycles", "tools and car supplies", "garden equipment"],
    },
    "stairs": {
        "synonyms": ["stairs", "staircase", "stairwell", "steps"],
        "typical": ["stairs between floors", "handrails"],
    },
    "elevator": {
        "synonyms": ["elevator", "lift"],
        "typical": ["elevator car between floors", "elevator buttons"],
    },
    "outside": {
        "synonyms": ["outside", "outdoor", "forecourt", "courtyard", "garden", "terrace", "balcony", "yard"],
        "typical": ["outdoor area", "plants and benches outdoors", "bicycles and smoking area"],
    },
}

# Concrete things commonly found in each type, from general knowledge (written without reading any generator's
# tables): an object's plausibility in a type is its best similarity to the type's ``typical`` phrases and these,
# so "toaster" lands on the kitchen's "toaster" rather than on whichever category sentence it happens to resemble.
OBJECTS = {
    "kitchen": ["kettle", "toaster", "microwave", "fridge", "coffee machine", "dishwasher", "oven", "stove", "blender",
                "kitchen sink", "cutting board", "frying pan", "saucepan", "mug", "plate", "bowl", "knife block",
                "spatula", "measuring cup", "mixing bowl", "oven mitt", "dish rack", "kitchen scale", "rice cooker",
                "can opener", "colander", "tea towel", "water jug"],
    "pantry": ["canned food", "cereal box", "pasta", "bag of rice", "flour", "sugar", "snacks", "crackers", "jam jar",
               "bottled water", "soda cans", "spices", "olive oil", "potatoes", "onions", "food containers"],
    "dining room": ["dining table", "dining chair", "tablecloth", "napkins", "placemat", "wine glass", "candles",
                    "serving dish", "salt shaker", "fruit bowl", "sideboard", "serving tray"],
    "restroom": ["toilet", "urinal", "washbasin", "soap dispenser", "hand dryer", "paper towel dispenser",
                 "toilet paper", "toilet brush", "mirror", "toothbrush", "toothpaste", "shampoo", "hairdryer",
                 "bath mat", "plunger", "air freshener", "shower", "bathtub", "razor"],
    "office": ["desk", "office chair", "computer", "laptop", "monitor", "keyboard", "computer mouse", "desk lamp",
               "stapler", "pen", "notebook", "filing cabinet", "folders", "calculator", "sticky notes", "scissors",
               "tape dispenser", "desk phone", "headset", "paper clips", "hole punch", "backpack", "charger",
               "usb stick"],
    "meeting room": ["conference table", "projector", "projection screen", "whiteboard", "whiteboard markers",
                     "whiteboard eraser", "conference phone", "webcam", "tv screen", "hdmi cable", "flip chart",
                     "laser pointer", "notepads"],
    "seminar room": ["lectern", "podium", "microphone", "rows of chairs", "student desks", "blackboard", "chalk",
                     "presenter remote", "loudspeaker"],
    "lounge": ["sofa", "couch", "armchair", "cushion", "blanket", "television", "tv remote", "coffee table",
               "magazines", "board games", "bean bag", "rug", "floor lamp", "foosball table", "game console",
               "newspaper"],
    "bedroom": ["bed", "pillow", "duvet", "wardrobe", "nightstand", "alarm clock", "bedside lamp", "pajamas",
                "slippers", "dresser", "clothes hangers", "suitcase"],
    "lobby": ["reception desk", "visitor sofa", "sign-in sheet", "umbrella stand", "coat rack", "information board",
              "building directory", "mailbox", "parcels", "security desk", "turnstile", "visitor badges",
              "brochures"],
    "corridor": ["fire extinguisher", "fire alarm", "emergency exit sign", "notice board", "water fountain",
                 "vending machine", "defibrillator", "recycling bins"],
    "storage": ["cardboard boxes", "shelves", "ladder", "step stool", "mop", "bucket", "broom", "vacuum cleaner",
                "toolbox", "stacked spare chairs", "reams of paper", "cleaning supplies", "extension cord",
                "light bulbs", "storage bins", "hand truck", "folding tables"],
    "copy room": ["photocopier", "printer", "scanner", "toner cartridge", "paper shredder", "laminator",
                  "paper cutter", "binding machine", "envelopes", "label maker", "mail slots", "fax machine"],
    "lab": ["oscilloscope", "multimeter", "soldering iron", "bench power supply", "screwdriver set", "allen keys",
            "pliers", "wire cutters", "3d printer", "robot arm", "mobile robot", "lidar", "breadboard",
            "arduino", "raspberry pi", "battery pack", "power drill", "vise", "safety goggles", "microscope",
            "lab coat"],
    "server room": ["server rack", "network switch", "router", "patch panel", "ethernet cables", "ups battery",
                    "hard drives", "backup tapes", "kvm console", "cooling unit", "fiber cables"],
    "library": ["books", "bookshelves", "encyclopedia", "dictionary", "journals", "reading lamp", "study desk",
                "globe", "atlas", "book cart", "catalog computer", "reading chair"],
    "laundry": ["washing machine", "tumble dryer", "laundry basket", "detergent", "fabric softener", "iron",
                "ironing board", "drying rack", "clothespins", "bleach"],
    "garage": ["car", "bicycle", "motorcycle", "car jack", "tire pump", "spare tire", "lawn mower", "wheelbarrow",
               "garden hose", "shovel", "rake", "motor oil", "jumper cables", "paint cans"],
    "stairs": ["handrail", "stair steps", "stair landing"],
    "elevator": ["elevator buttons", "elevator door", "floor indicator"],
    "outside": ["bench", "bicycle rack", "planters", "picnic table", "parasol", "smoking shelter", "trees",
                "garden chairs", "barbecue grill"],
}


# Room types that are almost never where a searched object is kept (the retriever down-weights them a little).
TRANSIT_TYPES = ("corridor", "stairs", "elevator", "outside")


def type_names() -> List[str]:
    return list(ROOM_TYPES)


def type_description(t: str) -> str:
    """A sentence describing the type (embedded for description-based type inference)."""
    e = ROOM_TYPES[t]
    return "a %s with %s" % (t, ", ".join(e["typical"][:4]))


def type_phrases(t: str) -> List[str]:
    """What type ``t`` is known to hold: its typical phrases, then its objects."""
    return list(ROOM_TYPES[t]["typical"]) + list(OBJECTS.get(t, ()))


def table_hash() -> str:
    return hashlib.sha256(json.dumps([ROOM_TYPES, OBJECTS], sort_keys=True).encode()).hexdigest()[:12]


def synonym_index() -> Dict[str, str]:
    """synonym (lowercase) -> type."""
    out = {}  # type: Dict[str, str]
    for t, e in ROOM_TYPES.items():
        out[t] = t
        for s in e["synonyms"]:
            out.setdefault(s.lower().replace("_", " "), t)
    return out
