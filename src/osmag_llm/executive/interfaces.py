"""What the search executive needs from the robot, as small interfaces (the ROS side implements them with the
``retrieve_nodes`` service, ``osmag/approach_pose`` or the map, ``move_base`` and ``detect_object``; the tests with
fakes).  ``should_stop()`` turns true on preemption or when the goal's time is up: a step polls it while it waits,
cancels what it started and raises :class:`~osmag_llm.executive.types.Preempted`.
"""
from typing import Callable, Optional, Tuple

from .types import Answer, DetectResult, NavResult, Pose2D, ResponseNode

StopFn = Callable[[], bool]
LookHint = Optional[Tuple[str, Tuple[float, float, float]]]     # (frame_id, (x, y, z)) or None


class Retriever(object):
    def retrieve(self, query: str, mode: str, timeout_s: float, should_stop: StopFn) -> Answer:
        """Response nodes, most likely first; raises RetrievalError (BadQuery for an unusable query)."""
        raise NotImplementedError


class Approacher(object):
    def approach(self, node: ResponseNode, timeout_s: float) -> Pose2D:
        """Where the robot should stand to look at ``node``; raises StepError when there is no such pose."""
        raise NotImplementedError


class Navigator(object):
    def navigate(self, pose: Pose2D, timeout_s: float, should_stop: StopFn) -> NavResult:
        """Drive to ``pose``; NavResult(ok=False, message) when it cannot (or not within ``timeout_s``)."""
        raise NotImplementedError


class Detector(object):
    def detect(self, object_name: str, look_hint: LookHint, timeout_s: float, should_stop: StopFn) -> DetectResult:
        """Look for the object from where the robot stands; DetectResult(ok=False) when the detection failed."""
        raise NotImplementedError
