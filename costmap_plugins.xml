<library path="lib/libosmag_costmap_layer">
  <class type="osmag_llm::OsmagLayer" base_class_type="costmap_2d::Layer">
    <description>
      Renders an osmAG map into the costmap: areas free, outlines lethal walls, passages carved open (closable
      doors), outside unknown; follows osmag/current_level and osmag/closed_passages of osmag_map_server. Replaces
      the static layer (sizes the costmap to the map) or overlays an existing one.
    </description>
  </class>
</library>
