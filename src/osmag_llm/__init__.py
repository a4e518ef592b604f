"""osmag_llm: zero-shot open-vocabulary object navigation on semantic osmAG maps (ROS-free core)."""

__version__ = "0.1.0"
