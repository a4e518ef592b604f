"""Monitoring (ROS-free): what rviz shows of a search (docs/monitoring.md).

- :mod:`.colors` - the one colour scheme of every marker and display (plan, passages, node states, laser, ...);
- :mod:`.text` - escaping, truncating and wrapping text for rviz text markers;
- :mod:`.panel` - the text the ``search_monitor`` node shows: query, answer, reasoning, current step, labels;
- :mod:`.footprint` - the simulated robot's body outline;
- :mod:`.rviz_config` - reading an rviz config: displays, topics, expected message types, the default view.

The rospy node is :mod:`.ros_node` (``scripts/search_monitor``).
"""
