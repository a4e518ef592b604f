"""osmag_llm.resources (where package files are) and osmag_llm.pose (yaw / quaternion / angle helpers)."""
import math
import os
import random
import stat

import pytest

from conftest import REPO
from osmag_llm import pose, resources


def test_source_root_is_this_checkout():
    assert os.path.samefile(resources.source_root(), REPO)
    assert os.path.samefile(resources.package_roots(use_rospkg=False)[0], REPO)


def test_find_root_and_resource_by_kind():
    prompts = os.path.join("config", "prompts")
    assert os.path.samefile(resources.find_resource(prompts, "dir", use_rospkg=False), os.path.join(REPO, prompts))
    assert resources.find_resource(prompts, "file", use_rospkg=False) is None      # a directory, not a file
    f = os.path.join(prompts, "verify_object.txt")
    assert os.path.samefile(resources.find_root(f, "file", use_rospkg=False), REPO)
    assert resources.find_root("config/no_such_thing.txt", use_rospkg=False) is None
    # a default path for messages when it exists nowhere
    assert resources.resource_path("config/no_such_thing.txt", use_rospkg=False) == \
        os.path.join(resources.source_root(), "config/no_such_thing.txt")
    with pytest.raises(ValueError, match="kind"):
        resources.find_root(prompts, "folder")


def test_callers_use_the_locator():
    from osmag_llm.enrichment.prompts import default_prompt_dir as enrich_dir
    from osmag_llm.retrieval.prompt import default_prompt_dir as retrieval_dir
    want = os.path.join(REPO, "config", "prompts")
    assert os.path.samefile(retrieval_dir(), want) and os.path.samefile(enrich_dir(), want)


def test_find_binary_follows_the_env(tmp_path, monkeypatch):
    exe = tmp_path / "osmag_fake_tool"
    exe.write_text("#!/bin/sh\nexit 0\n")
    monkeypatch.setenv(resources.BIN_ENV, str(tmp_path))
    assert resources.binary_dirs()[0] == str(tmp_path)
    assert resources.find_binary("osmag_fake_tool") is None                 # not executable yet
    exe.chmod(exe.stat().st_mode | stat.S_IXUSR)
    assert resources.find_binary("osmag_fake_tool") == str(exe)
    from osmag_llm.cli.native import find_binary as cli_find_binary
    assert cli_find_binary("osmag_fake_tool") == str(exe)


def test_wrap_angle_and_diff():
    for a, want in ((0.0, 0.0), (3 * math.pi, math.pi), (-0.5 * math.pi, -0.5 * math.pi), (2 * math.pi + 0.1, 0.1),
                    (-7.0, -7.0 + 2 * math.pi)):
        assert pose.wrap_angle(a) == pytest.approx(want, abs=1e-12)
    assert pose.angle_diff(math.radians(170), math.radians(-170)) == pytest.approx(math.radians(-20))


class _Q(object):
    def __init__(self, q):
        self.x, self.y, self.z, self.w = q


def test_yaw_round_trip_and_roll_pitch_ignored():
    rng = random.Random(4)
    for _ in range(200):
        yaw = rng.uniform(-math.pi, math.pi)
        q = pose.quaternion_from_yaw(yaw)
        assert sum(c * c for c in q) == pytest.approx(1.0)
        assert pose.yaw_of(_Q(q)) == pytest.approx(yaw, abs=1e-12)
    # yaw 0.3 after a pitch of 0.2 (q = q_yaw * q_pitch): the heading is still 0.3
    cy, sy, cp, sp = math.cos(0.15), math.sin(0.15), math.cos(0.1), math.sin(0.1)
    q = (-sy * sp, cy * sp, sy * cp, cy * cp)
    assert pose.yaw_of_quaternion(*q) == pytest.approx(0.3, abs=1e-12)
