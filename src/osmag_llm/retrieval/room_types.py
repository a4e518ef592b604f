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

# Room types that are almost never where a searched object is kept (the retriever down-weights them a little).
TRANSIT_TYPES = ("corridor", "stairs", "elevator", "outside")


def type_names() -> List[str]:
    return list(ROOM_TYPES)


def type_description(t: str) -> str:
    """A sentence describing the type (embedded for description-based type inference)."""
    e = ROOM_TYPES[t]
    return "a %s with %s" % (t, ", ".join(e["typical"][:4]))


def table_hash() -> str:
    return hashlib.sha256(json.dumps(ROOM_TYPES, sort_keys=True).encode()).hexdigest()[:12]


def synonym_index() -> Dict[str, str]:
    """synonym (lowercase) -> type."""
    out = {}  # type: Dict[str, str]
    for t, e in ROOM_TYPES.items():
        out[t] = t
        for s in e["synonyms"]:
            out.setdefault(s.lower().replace("_", " "), t)
    return out
