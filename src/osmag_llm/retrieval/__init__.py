"""Object retrieval (paper Sec. "Object Retrieval"): query + semantic-osmAG map -> ranked response nodes.

ROS-free; the ROS service is ``scripts/retrieval_server``, the CLI ``osmag retrieve``.  See docs/retrieval.md.

    from osmag_llm.retrieval import Retriever, RetrievalConfig
    res = Retriever("maps/demo_building.osm").retrieve("coffee machine")
"""
from .config import ConfigError, RetrievalConfig, load_yaml
from .embedder import ModelDirError
from .prompt import PromptError, PromptSet, simplified_map
from .result import (BACKEND_ERROR, BAD_QUERY, MAP_ERROR, NO_MATCH, SUCCESS, ResponseNode, RetrievalResult)
from .retriever import Retriever

__all__ = ["Retriever", "RetrievalConfig", "RetrievalResult", "ResponseNode", "ConfigError", "ModelDirError",
           "PromptError", "PromptSet", "simplified_map", "load_yaml", "SUCCESS", "NO_MATCH", "BACKEND_ERROR",
           "BAD_QUERY", "MAP_ERROR"]
