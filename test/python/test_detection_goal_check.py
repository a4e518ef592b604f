"""DetectObject goal validation (issue #13): what is refused with BAD_GOAL before anything moves.
The action server path (state ABORTED, outcome BAD_GOAL, no head command) is test/rostest/detection_rostest.py."""
import math

import pytest

from osmag_llm.detection.goal_check import goal_error

NAN, INF = float("nan"), float("inf")


def test_good_goals_pass():
    assert goal_error("", [0.0, 0.7, -1.4], "", (NAN, NAN, NAN), 0.0) is None   # no frame: the hint is unused
    assert goal_error("look", [], "map", (1.0, 2.0, 0.8), 20.0) is None
    assert goal_error("watch", [], "", (0, 0, 0), 3600.0) is None


def test_the_object_is_checked_when_given():
    assert goal_error("", [], "", (0, 0, 0), 1.0, "kettle") is None
    assert "object is empty" in goal_error("", [], "", (0, 0, 0), 1.0, "  ")
    assert "at most 200 characters, got 100000" in goal_error("", [], "", (0, 0, 0), 1.0, "x" * 100000)


@pytest.mark.parametrize("args,needle", [
    (("peek", [], "", (0, 0, 0), 1.0), "mode"),
    (("", [0.0, NAN], "", (0, 0, 0), 1.0), "pan_angles[1]"),
    (("", [INF], "", (0, 0, 0), 1.0), "pan_angles[0]"),
    (("", [7.0], "", (0, 0, 0), 1.0), "pan_angles[0]"),
    (("", [0.1] * 65, "", (0, 0, 0), 1.0), "at most 64"),
    (("", [], "map", (NAN, 0, 0), 1.0), "look_hint.point.x"),
    (("", [], "map", (0, 0, -INF), 1.0), "look_hint.point.z"),
    (("", [], "map", (0, 1e9, 0), 1.0), "look_hint.point.y"),
    (("", [], "", (0, 0, 0), NAN), "timeout_s"),
    (("", [], "", (0, 0, 0), -1.0), "timeout_s"),
    (("", [], "", (0, 0, 0), 1e7), "timeout_s"),
])
def test_bad_goals_name_the_field(args, needle):
    err = goal_error(*args)
    assert err is not None and needle in err, err
    assert "\n" not in err


def test_server_checks_before_the_head_moves():
    import os
    from conftest import REPO
    with open(os.path.join(REPO, "src", "osmag_llm", "detection", "ros_node.py")) as f:
        src = f.read()
    body = src[src.index("def _execute(self, goal):"):]
    assert body.index("_refuse_bad_goal(goal)") < body.index("begin_goal") < body.index("self.search.run")
    assert math.isnan(NAN)
