<!-- osmag_map_server: one level of an osmAG map as a latched occupancy grid (osmag/map, osmag/static_map), the
     current level (osmag/current_level), the doors (osmag/closed_passages), rviz markers (osmag/markers) and the
     static tf map -> osmag.  docs/rendering.md.

       roslaunch osmag_llm osmag_map_server.launch osmag_file:=$(rospack find osmag_llm)/maps/demo_building.osm
       roslaunch osmag_llm osmag_map_server.launch osmag_file:=... level:=2 map_to_osmag_yaw:=0.012 rviz:=true
       roslaunch osmag_llm osmag_map_server.launch osmag_file:=... as_map:=true   # the render IS the robot's map

     as_map:=true remaps osmag/map and osmag/static_map to map and static_map (then nothing else may publish them,
     e.g. no map_server for AMCL); with it, frame_id:=map makes the osmag frame the robot's map frame (leave
     map_to_osmag at identity). -->
<launch>
  <arg name="osmag_file"/>
  <arg name="level" default=""/>               <!-- "": the lowest level of the map -->
  <arg name="resolution" default="0.05"/>
  <arg name="frame_id" default="osmag"/>
  <arg name="map_frame" default="map"/>
  <arg name="map_to_osmag_x" default="0.0"/>
  <arg name="map_to_osmag_y" default="0.0"/>
  <arg name="map_to_osmag_yaw" default="0.0"/>
  <arg name="map_to_osmag_scale" default="1.0"/>
  <arg name="closed_passages" default="[]"/>   <!-- YAML list of passage ids / names -->
  <arg name="as_map" default="false"/>
  <arg name="rviz" default="false"/>

  <node pkg="osmag_llm" type="osmag_map_server" name="osmag_map_server" output="screen">
    <rosparam command="load" file="$(find osmag_llm)/config/osmag_map_server.yaml"/>
    <param name="osmag_file" value="$(arg osmag_file)"/>
    <param name="level" type="str" value="$(arg level)"/>
    <param name="resolution" value="$(arg resolution)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <rosparam subst_value="true" param="closed_passages">$(arg closed_passages)</rosparam>
    <rosparam subst_value="true" param="map_to_osmag">
      {x: $(arg map_to_osmag_x), y: $(arg map_to_osmag_y), yaw: $(arg map_to_osmag_yaw), scale: $(arg map_to_osmag_scale)}
    </rosparam>
    <remap if="$(arg as_map)" from="osmag/map" to="map"/>
    <remap if="$(arg as_map)" from="osmag/static_map" to="static_map"/>
    <remap if="$(arg as_map)" from="osmag/map_metadata" to="map_metadata"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find osmag_llm)/rviz/osmag.rviz"/>
</launch>
