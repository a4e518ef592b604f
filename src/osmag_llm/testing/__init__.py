"""Test helpers shared by the suites of several parts (ROS-free): :mod:`.fake_openai`."""
