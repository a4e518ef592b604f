<library path="lib/libosmag_global_planner">
  <class name="osmag_llm/OsmagGlobalPlanner" type="osmag_llm::OsmagGlobalPlanner"
         base_class_type="nav_core::BaseGlobalPlanner">
    <description>
      A* on the global costmap (8-connected, octile heuristic, step cost from the costmap's inflation costs), start
      and goal snapped to the nearest free cell, optional line-of-sight shortcutting. docs/navigation.md.
    </description>
  </class>
</library>
