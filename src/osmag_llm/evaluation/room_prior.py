"""The baseline sweep's room prior: which kinds of room an object is most plausibly in (ROS-free).

Written for the evaluation's baseline, independently of the benchmark generator's tables
(``osmag_llm.benchmark.tables``) and of the retriever's (``osmag_llm.retrieval``): a coarse common-sense list by
object word, so that the baseline does not share the generator's distributions.  A room's kind comes from the words
of its name, usage tag and description (:func:`room_kinds`); the query's own room constraint ("... in the
kitchen") wins over the table (:func:`plausible_kinds`).
"""
import re
from typing import Dict, List, Sequence

#: room kind -> words that name it (in a room's name / usage / description, or in a query)
KIND_WORDS = {
    "kitchen": ["kitchen", "kitchenette", "pantry", "canteen", "cafeteria", "tea"],
    "office": ["office", "workspace", "cubicle", "study"],
    "meeting": ["meeting", "conference", "boardroom", "seminar", "classroom", "lecture", "training"],
    "restroom": ["restroom", "toilet", "wc", "washroom", "bathroom", "lavatory"],
    "storage": ["storage", "store", "closet", "depot", "supply", "copy", "print"],
    "lab": ["lab", "laboratory", "workshop", "server", "electronics", "robotics", "maker"],
    "lounge": ["lounge", "living", "common", "break", "reception", "lobby", "library", "waiting"],
    "corridor": ["corridor", "hallway", "hall", "passage"],
}

#: object word -> room kinds, most plausible first (the first word of the object found here decides)
OBJECT_KINDS = {
    "fridge": ["kitchen"], "microwave": ["kitchen"], "kettle": ["kitchen"], "coffee": ["kitchen", "lounge"],
    "sink": ["kitchen", "restroom"], "toaster": ["kitchen"], "dish": ["kitchen"], "cup": ["kitchen", "office"],
    "mug": ["kitchen", "office"], "food": ["kitchen"], "snack": ["kitchen"], "water": ["kitchen", "corridor"],
    "bottle": ["kitchen", "office"], "lunch": ["kitchen"], "fruit": ["kitchen"], "rice": ["kitchen"],
    "blender": ["kitchen"], "freezer": ["kitchen", "storage"], "cereal": ["kitchen"], "tea": ["kitchen"],
    "toilet": ["restroom"], "soap": ["restroom", "kitchen"], "towel": ["restroom", "kitchen"],
    "mirror": ["restroom"], "dryer": ["restroom"], "mop": ["storage", "restroom"], "paper": ["storage", "office"],
    "desk": ["office"], "chair": ["office", "meeting"], "monitor": ["office", "lab"], "keyboard": ["office"],
    "laptop": ["office", "meeting"], "stapler": ["office", "storage"], "notebook": ["office"], "pen": ["office"],
    "printer": ["storage", "office"], "photocopier": ["storage"], "shredder": ["storage", "office"],
    "toner": ["storage"], "envelope": ["storage", "office"], "cabinet": ["office", "storage"],
    "whiteboard": ["meeting", "office"], "projector": ["meeting"], "screen": ["meeting"], "lectern": ["meeting"],
    "microphone": ["meeting"], "marker": ["meeting", "office"], "table": ["meeting", "kitchen"],
    "phone": ["office", "meeting"], "television": ["lounge", "meeting"], "tv": ["lounge", "meeting"],
    "remote": ["lounge", "meeting"], "sofa": ["lounge"], "armchair": ["lounge"], "cushion": ["lounge"],
    "magazine": ["lounge"], "book": ["lounge", "office"], "bookshelf": ["lounge", "office"],
    "plant": ["lounge", "office"], "game": ["lounge"], "blanket": ["lounge"],
    "box": ["storage"], "ladder": ["storage"], "vacuum": ["storage"], "toolbox": ["lab", "storage"],
    "tool": ["lab", "storage"], "shelf": ["storage"], "cable": ["lab", "storage"], "bulb": ["storage"],
    "tape": ["storage", "lab"], "cord": ["storage"], "cart": ["storage"], "trolley": ["storage", "lab"],
    "robot": ["lab"], "oscilloscope": ["lab"], "printer3d": ["lab"], "soldering": ["lab"], "multimeter": ["lab"],
    "screwdriver": ["lab", "storage"], "drill": ["lab"], "saw": ["lab"], "workbench": ["lab"],
    "battery": ["lab", "storage"], "sensor": ["lab"], "server": ["lab"], "rack": ["lab", "storage"],
    "extinguisher": ["corridor"], "vending": ["corridor", "kitchen"], "bench": ["corridor", "lounge"],
    "bin": ["kitchen", "office"], "umbrella": ["lounge", "corridor"], "bag": ["office", "lounge"],
}

_WORD = re.compile(r"[a-z0-9]+")


def words(text: str) -> List[str]:
    out = []
    for w in _WORD.findall((text or "").lower()):
        out.append(w[:-1] if len(w) > 3 and w.endswith("s") and not w.endswith("ss") else w)
    return out


def room_kinds(area) -> List[str]:
    """The kinds whose words appear in the area's name, usage tag or description (table order)."""
    ws = set(words(" ".join([area.name or "", area.usage or "", area.description or ""])))
    return [k for k, kw in KIND_WORDS.items() if ws & set(kw)]


def plausible_kinds(query: str, object_name: str) -> List[str]:
    """The query's own room constraint when it names a kind ("in the kitchen"), else the table's kinds of the
    object's words (the last word first: "coffee mug" -> mug), else []."""
    q = words(query)
    obj = words(object_name)
    rest = [w for w in q if w not in obj]
    named = [k for k, kw in KIND_WORDS.items() if set(rest) & set(kw)]
    if named:
        return named
    for w in reversed(obj):
        if w in OBJECT_KINDS:
            return list(OBJECT_KINDS[w])
    return []


def kinds_table() -> Dict[str, Sequence[str]]:
    return dict(OBJECT_KINDS)
