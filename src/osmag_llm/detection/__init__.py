"""On-line object detection (ROS-free core): the paper's "On-line Object Detection" step.

At a response node the robot looks around (:mod:`.schedule`, through a :class:`.interfaces.Head`),
captures synchronized RGB + depth (:class:`.interfaces.Camera`), an open-vocabulary detector
proposes boxes (:mod:`.detector`, backends in :mod:`.backends`), a VLM verifies each crop
(:mod:`.verifier`), and the confirmed box is localized from depth (:mod:`.depth3d`) in the map
frame (:class:`.interfaces.Transformer`).  :class:`.search.DetectionSearch` runs one goal;
its ``ros_*.py`` modules (:mod:`.ros_node`, the node) bind it to ROS (action ``detect_object``).  docs/detection.md.
"""
from . import outcome
from .boxes import Box, Detection
from .result import Candidate, DetectionResult
from .schedule import View, build_schedule

__all__ = ['outcome', 'Box', 'Detection', 'Candidate', 'DetectionResult', 'View', 'build_schedule']
