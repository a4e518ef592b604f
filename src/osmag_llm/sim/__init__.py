"""The simulator's ROS-free core (docs/simulator.md): world truth from a world file over a semantic-osmAG map,
walls with passage gaps, a differential-drive base, a pan/tilt head, a pinhole camera with synthetic RGB + depth,
a planar laser, and which objects the camera sees (the ``VisibleObjects`` service's answer).
``ros_node`` (rospy) is the thin ``osmag_sim`` node around it.
"""
from .camera import HeadGeometry, Intrinsics, Sighting, VisibilityParams, camera_pose, visible_objects
from .simulator import SimParams, Simulator, Transform2D
from osmag_llm.map.walls import level_walls, raycast, segment_blocked
from .world import Obstacle, StartPose, World, WorldError, WorldObject, build_world, load_world

__all__ = ["HeadGeometry", "Intrinsics", "Sighting", "VisibilityParams", "camera_pose", "visible_objects",
           "SimParams", "Simulator", "Transform2D", "level_walls", "raycast", "segment_blocked", "Obstacle",
           "StartPose", "World", "WorldError", "WorldObject", "build_world", "load_world"]
