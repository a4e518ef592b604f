"""The colour scheme of everything rviz shows (docs/monitoring.md has the legend).

One meaning per colour: green is only "found", red is only "closed passage", the plan, the passages, the laser
and the search-node states all have their own hue.  Marker code takes its colours from here (``rgb(name)``);
the rviz configs use ``rviz_color(name)`` ("R; G; B", 0-255) for display colours.
"""
from typing import Dict, Tuple

RGB = Tuple[float, float, float]

# name -> (r, g, b) in 0..1; the legend of docs/monitoring.md lists them in this order.
SCHEME = {
    # the map (osmag_map_server markers)
    'room': (0.15, 0.35, 0.85),             # room outlines: blue
    'structure': (0.45, 0.45, 0.45),        # structure outlines: grey
    'outside': (0.45, 0.55, 0.20),          # outside areas: olive
    'stairs': (0.80, 0.70, 0.35),           # stairs / elevators: khaki
    'area_name': (0.08, 0.08, 0.25),        # room names (on the light grid): near-black blue
    'passage_open': (1.00, 1.00, 1.00),     # open passages: white
    'passage_closed': (0.90, 0.10, 0.10),   # closed passages: red
    'map_object': (0.60, 0.35, 0.15),       # object nodes of the map: brown
    'map_viewpoint': (0.00, 0.55, 0.55),    # viewpoint nodes of the map: dark teal
    # navigation and sensors
    'plan': (0.00, 0.75, 1.00),             # the navigator's plan: azure
    'laser': (1.00, 0.40, 0.75),            # laser scan: pink
    'robot': (1.00, 0.85, 0.55),            # the simulated robot's body: sand
    'robot_heading': (0.20, 0.20, 0.20),    # its heading wedge: dark grey
    # search-node states (search_executive progress, search_monitor labels)
    'pending': (0.75, 0.75, 0.75),          # not visited yet: light grey
    'current': (1.00, 0.90, 0.00),          # being approached / searched now: yellow
    'searched': (0.60, 0.35, 0.95),         # searched, not there: violet
    'found': (0.10, 0.90, 0.10),            # found: green (only this)
    'failed': (1.00, 0.50, 0.00),           # navigation / approach / detection failed: orange
    'skipped': (0.40, 0.45, 0.70),          # skipped (other level, revisit): slate
    # the retrieval answer (ranked rooms: light to dark)
    'answer_1': (1.00, 1.00, 1.00),
    'answer_2': (0.80, 0.93, 1.00),
    'answer_3': (0.60, 0.80, 0.95),
    # text of the search_monitor panel
    'text': (1.00, 1.00, 1.00),             # query, answer, labels: white
    'reasoning': (0.85, 0.85, 0.70),        # the LLM's reasoning: pale yellow-grey
    'step': (1.00, 0.90, 0.00),             # the current step: yellow (= current)
    # labels at nodes (drawn over the light grid: dark)
    'label': (0.05, 0.05, 0.05),            # answer / node labels: black
    'label_current': (0.55, 0.30, 0.00),    # the node being searched now: dark amber
    'label_found': (0.00, 0.45, 0.00),      # where it was found: dark green
    'world_label': (0.45, 0.00, 0.45),      # the simulator's world truth labels: dark magenta
}

# Colours that must be told apart on screen (each pair at least MIN_DISTANCE apart in RGB).
DISTINCT = ('room', 'passage_open', 'passage_closed', 'map_object', 'map_viewpoint', 'plan', 'laser', 'pending',
            'current', 'searched', 'found', 'failed', 'skipped', 'stairs', 'robot')
MIN_DISTANCE = 0.25

# executive visit status (osmag_llm.executive.types) -> scheme name
STATUS = {
    'pending': 'pending', 'current': 'current', 'found': 'found', 'not_found': 'searched',
    'approach_failed': 'failed', 'navigation_failed': 'failed', 'detection_failed': 'failed',
    'skipped_other_level': 'skipped', 'skipped_already_searched': 'skipped', 'skipped_budget': 'skipped',
    'skipped_moved': 'skipped', 'interrupted': 'pending',
}


def rgb(name: str) -> RGB:
    """(r, g, b) in 0..1 of a scheme colour; KeyError names the colour and the known ones."""
    try:
        return SCHEME[name]
    except KeyError:
        raise KeyError('no colour %r in the scheme (known: %s)' % (name, ', '.join(sorted(SCHEME))))


def rviz_color(name: str) -> str:
    """The rviz config form "R; G; B" (0-255) of a scheme colour."""
    return '; '.join(str(int(round(255 * c))) for c in rgb(name))


def status_rgb(status: str) -> RGB:
    """Colour of an executive visit status ("searched", "nav_failed", ...); unknown -> pending."""
    return rgb(STATUS.get(str(status).lower(), 'pending'))


def answer_rgb(room_index: int) -> RGB:
    """Colour of the answer's room by its 0-based index (rank order); rooms after the third share the third's."""
    return rgb('answer_%d' % (min(max(int(room_index), 0), 2) + 1))


def distance(a: RGB, b: RGB) -> float:
    return sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5


def clashes() -> Dict[Tuple[str, str], float]:
    """Pairs of DISTINCT colours closer than MIN_DISTANCE (empty when the scheme is good)."""
    out = {}
    for i, a in enumerate(DISTINCT):
        for b in DISTINCT[i + 1:]:
            d = distance(SCHEME[a], SCHEME[b])
            if d < MIN_DISTANCE:
                out[(a, b)] = d
    return out
