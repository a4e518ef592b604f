"""Outcome codes of a detection search, their actionlib terminal states, and the exceptions
that carry an outcome out of any step of the search.

The codes equal the constants of ``osmag_llm/DetectObjectResult`` (action/DetectObject.action);
a ROS test checks that they stay equal.  actionlib mapping (docs/detection.md):

    SUCCESS, NOT_FOUND                  -> SUCCEEDED   (``found`` tells which)
    PREEMPTED                           -> PREEMPTED
    every other outcome (the errors)    -> ABORTED
"""

SUCCESS = 0
NOT_FOUND = 1
CAMERA_TIMEOUT = 2
HEAD_ERROR = 3
DETECTOR_ERROR = 4
VERIFIER_ERROR = 5
PREEMPTED = 6
TIMEOUT = 7
TF_ERROR = 8
CAMERA_ERROR = 9
BAD_GOAL = 10          # non-finite look_hint / pan angles / timeout, unknown mode: nothing moved

NAMES = {
    SUCCESS: 'SUCCESS',
    NOT_FOUND: 'NOT_FOUND',
    CAMERA_TIMEOUT: 'CAMERA_TIMEOUT',
    HEAD_ERROR: 'HEAD_ERROR',
    DETECTOR_ERROR: 'DETECTOR_ERROR',
    VERIFIER_ERROR: 'VERIFIER_ERROR',
    PREEMPTED: 'PREEMPTED',
    TIMEOUT: 'TIMEOUT',
    TF_ERROR: 'TF_ERROR',
    CAMERA_ERROR: 'CAMERA_ERROR',
    BAD_GOAL: 'BAD_GOAL',
}

# actionlib terminal states (names of actionlib_msgs/GoalStatus constants)
SUCCEEDED = 'SUCCEEDED'
ABORTED = 'ABORTED'
PREEMPTED_STATE = 'PREEMPTED'


def name(outcome):
    """``'NOT_FOUND'`` for 1; ``'UNKNOWN(42)'`` for an unknown code."""
    return NAMES.get(outcome, 'UNKNOWN(%s)' % outcome)


def action_state(outcome):
    """The actionlib terminal state a goal ending with ``outcome`` gets."""
    if outcome in (SUCCESS, NOT_FOUND):
        return SUCCEEDED
    if outcome == PREEMPTED:
        return PREEMPTED_STATE
    return ABORTED


class DetectionFailure(Exception):
    """A step of the search failed; ``outcome`` is the result code the goal ends with."""

    outcome = DETECTOR_ERROR

    def __init__(self, message, outcome=None):
        super(DetectionFailure, self).__init__(message)
        if outcome is not None:
            self.outcome = outcome

    @property
    def message(self):
        return str(self)


class CameraTimeout(DetectionFailure):
    outcome = CAMERA_TIMEOUT


class CameraError(DetectionFailure):
    outcome = CAMERA_ERROR


class HeadError(DetectionFailure):
    outcome = HEAD_ERROR


class DetectorError(DetectionFailure):
    outcome = DETECTOR_ERROR


class VerifierError(DetectionFailure):
    outcome = VERIFIER_ERROR


class TfError(DetectionFailure):
    outcome = TF_ERROR


class Preempted(DetectionFailure):
    outcome = PREEMPTED


class SearchTimeout(DetectionFailure):
    outcome = TIMEOUT
