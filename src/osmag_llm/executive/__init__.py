"""The search executive's ROS-free core (docs/executive.md): query -> response nodes -> for each node an approach
pose, a navigation goal and a detection, stopping at the first found.  The steps are injected interfaces
(:mod:`.interfaces`), so the state machine (:mod:`.search`) runs against fakes in the tests and against
``retrieve_nodes`` / ``osmag/approach_pose`` / ``move_base`` / ``detect_object`` in ``ros_node``.
"""
from .approach import MapApproacher, NodeApproacher
from .interfaces import (UNREACHABLE, Approacher, Detector, EuclideanPathLengths, Navigator, ObservationSink,
                         PathLengths, RetrieveRequest, Retriever, SystemCheck, drop_excluded)
from .search import ExecutiveConfig, SearchExecutive, look_hint, object_of_query
from .types import (Answer, DetectResult, NavResult, Pose2D, Preempted, ResponseNode, RetrievalError, Round,
                    SearchResult, StepError, SystemUnavailable, Visit)

__all__ = ["MapApproacher", "NodeApproacher", "Approacher", "Detector", "Navigator", "Retriever", "UNREACHABLE",
           "EuclideanPathLengths", "ObservationSink", "PathLengths", "RetrieveRequest", "SystemCheck", "drop_excluded",
           "Round", "SystemUnavailable",
           "ExecutiveConfig", "SearchExecutive", "look_hint", "object_of_query", "Answer", "DetectResult",
           "NavResult", "Pose2D", "Preempted", "ResponseNode", "RetrievalError", "SearchResult", "StepError",
           "Visit"]
