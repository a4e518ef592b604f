"""Shared fixtures for the Python suites.  ROS-free unless a test is marked ``ros``."""
import os
import sys

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SRC = os.path.join(REPO, "src")
if SRC not in sys.path:
    sys.path.append(SRC)  # after a sourced devel space, whose osmag_llm also holds the generated msg modules

DATA = os.path.join(REPO, "test", "data")
SHARED_MAPS = os.path.abspath(os.path.join(REPO, "..", "shared", "maps"))
DEMO_MAP = os.path.join(REPO, "maps", "demo_building.osm")


@pytest.fixture
def shared_maps_dir():
    if not os.path.isdir(SHARED_MAPS):
        pytest.skip("../shared/maps is absent (it sits beside the repository in CI; a user's checkout has none)")
    return SHARED_MAPS
