"""The osmAG map model (ROS-free): load, query and write osmAG / semantic-osmAG maps.

    from osmag_llm.map import load_map
    m = load_map("maps/demo_building.osm")
    for a in m.areas_on_level("1"): print(a.sid, a.name, a.parent)
"""
from .errors import MapError, MapWarning
from .loader import build_map, load_map, load_map_bytes
from .model import (BY_ID, BY_NAME, CONTAINED, INFERRED, NONE, OBJECT, UNRESOLVED, VIEWPOINT, Area, Furniture, Node,
                    OsmagMap, Passage, RefStats, SemanticNode)
from .geo import LocalTangentPlane

__all__ = ["MapError", "MapWarning", "load_map", "load_map_bytes", "build_map", "OsmagMap", "Area", "Passage",
           "Node", "Furniture", "SemanticNode", "RefStats", "LocalTangentPlane", "OBJECT", "VIEWPOINT", "BY_ID",
           "BY_NAME", "CONTAINED", "INFERRED", "NONE", "UNRESOLVED"]
