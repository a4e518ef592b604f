<library path="lib/libosmag_global_planner">
  <class name="osmag_llm/OsmagGlobalPlanner" type="osmag_llm::OsmagGlobalPlanner"
         base_class_type="nav_core::BaseGlobalPlanner">
    <description>
      Hierarchical planner on the global costmap: a route over the osmAG passage graph (door costs per area,
      computed on first need and cached, invalidated where the costmap changes), then A* guided by the door fields
      inside the route's areas (plain A* as fallback); the costmap is mirrored by changed tiles, not copied per
      plan; start/goal in any tf frame; the published plan is densified to ~plan_spacing whatever the shortcut.
      Reads ~osmag_file; follows osmag/current_level. docs/navigation.md.
    </description>
  </class>
</library>
