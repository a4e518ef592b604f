<!-- The search executive (docs/executive.md):
       roslaunch osmag_llm search_executive.launch map_file:=$(rospack find osmag_llm)/maps/demo_building.osm
     Serves find_object (osmag_llm/FindObjectAction); needs retrieve_nodes, move_base and detect_object
     (and uses osmag/approach_pose when it runs).  Try it:
       rostopic pub -1 /find_object/goal osmag_llm/FindObjectActionGoal '{goal: {query: "find the measuring cup"}}'
-->
<launch>
  <arg name="map_file" default="$(find osmag_llm)/maps/demo_building.osm"/>
  <arg name="config_file" default="$(find osmag_llm)/config/executive.yaml"/>
  <arg name="output" default="screen"/>

  <node pkg="osmag_llm" type="search_executive" name="search_executive" output="$(arg output)" required="true">
    <rosparam command="load" file="$(arg config_file)"/>
    <param name="osmag_file" value="$(arg map_file)"/>
  </node>
</launch>
