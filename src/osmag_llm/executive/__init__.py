"""The search executive's ROS-free core (docs/executive.md): query -> response nodes -> for each node an approach
pose, a navigation goal and a detection, stopping at the first found.  The steps are injected interfaces
(:mod:`.interfaces`), so the state machine (:mod:`.search`) runs against fakes in the tests and against
``retrieve_nodes`` / ``osmag/approach_pose`` / ``move_base`` / ``detect_object`` in ``ros_node``.
"""
from .approach import MapApproacher, NodeApproacher
from .interfaces import Approacher, Detector, Navigator, Retriever
from .search import ExecutiveConfig, SearchExecutive, look_hint, object_of_query
from .types import (Answer, DetectResult, NavResult, Pose2D, Preempted, ResponseNode, RetrievalError, SearchResult,
                    StepError, Visit)

__all__ = ["MapApproacher", "NodeApproacher", "Approacher", "Detector", "Navigator", "Retriever",
           "ExecutiveConfig", "SearchExecutive", "look_hint", "object_of_query", "Answer", "DetectResult",
           "NavResult", "Pose2D", "Preempted", "ResponseNode", "RetrievalError", "SearchResult", "StepError",
           "Visit"]
