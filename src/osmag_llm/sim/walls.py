"""Deprecated location: the walls of a level now live in :mod:`osmag_llm.map.walls` (used by the simulator, the
executive and the evaluation alike). This module re-exports them for existing imports."""
from osmag_llm.map.walls import (MIN_SEGMENT, box_edges, distance_to_walls, level_walls, raycast,  # noqa: F401
                                 segment_blocked)
