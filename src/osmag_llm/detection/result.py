"""What a search returns: the result (mirrors ``DetectObjectResult``) and the record of every
candidate box looked at (for the debug image and the logs)."""
from dataclasses import dataclass, field
from typing import Any, List, Optional, Tuple

from . import outcome as oc
from .boxes import Box, Detection


@dataclass
class Candidate:
    """One detector box of one view and what became of it.  ``status``: ``accepted``,
    ``rejected`` (verifier said no), ``no_depth`` (no valid depth in the box), ``skipped``
    (over the per-view crop cap, or the search stopped first), ``error`` (verifier failed and
    the policy was to reject)."""

    view: int
    detection: Detection
    status: str = 'skipped'
    answer: str = ''
    position_camera: Optional[Tuple[float, float, float]] = None
    position: Optional[Tuple[float, float, float]] = None


@dataclass
class DetectionResult:
    outcome: int
    message: str = ''
    found: bool = False
    label: str = ''
    confidence: float = 0.0
    box: Optional[Box] = None
    crop: Any = None                       # RGB array of the box with the crop margin, or None
    position: Optional[Tuple[float, float, float]] = None          # in position_frame (map)
    position_frame: str = ''
    position_camera: Optional[Tuple[float, float, float]] = None   # in camera_frame
    camera_frame: str = ''
    stamp: float = 0.0                     # of the frame the object was found in
    verifier_answer: str = ''
    views_checked: int = 0
    views_total: int = 0
    view: int = 0                          # 1-based view the object was found in (0: none)
    pan: float = 0.0
    candidates: List[Candidate] = field(default_factory=list)
    elapsed_s: float = 0.0

    @property
    def outcome_name(self):
        return oc.name(self.outcome)

    @property
    def action_state(self):
        """The actionlib terminal state: SUCCEEDED, ABORTED or PREEMPTED."""
        return oc.action_state(self.outcome)
