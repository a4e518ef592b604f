"""The simplified text map an LLM sees (``osmag strip``): hierarchy, rooms and semantic nodes with stable ids; no
coordinates, no polygons.  The format is defined and documented by :mod:`osmag_llm.retrieval.prompt`."""
from .map.model import OsmagMap


def simplified_map_text(m: OsmagMap, with_nodes: bool = True) -> str:
    from .retrieval.prompt import simplified_map
    return simplified_map(m, with_nodes=with_nodes)
