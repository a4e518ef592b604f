<!-- Object retrieval service (docs/retrieval.md):
       roslaunch osmag_llm retrieval.launch map_file:=$(rospack find osmag_llm)/maps/demo_building.osm
       roslaunch osmag_llm retrieval.launch backend:=openai base_url:=http://localhost:8000/v1 model:=Qwen2.5-7B-Instruct
     Serves retrieve_nodes (osmag_llm/RetrieveNodes); publishes retrieval_server/answer_markers for rviz. -->
<launch>
  <arg name="map_file" default="$(find osmag_llm)/maps/demo_building.osm"/>
  <arg name="config_file" default="$(find osmag_llm)/config/retrieval.yaml"/>
  <arg name="backend" default="offline"/>
  <arg name="mode" default="auto"/>
  <arg name="model_dir" default=""/>
  <arg name="cache_dir" default=""/>
  <arg name="base_url" default="https://api.openai.com/v1"/>
  <arg name="model" default="gpt-4o-mini"/>
  <arg name="api_key_env" default="OPENAI_API_KEY"/>
  <!-- the key lives in this file (mode 0600); never pass a key as an arg, param or launch-prefix: roslaunch logs
       all of them, and its environment (docs/hardening.md) -->
  <arg name="api_key_file" default="$(optenv HOME /root)/.config/osmag_llm/api_key"/>
  <arg name="frame_id" default="osmag"/>
  <arg name="output" default="screen"/>

  <node pkg="osmag_llm" type="retrieval_server" name="retrieval_server" output="$(arg output)" required="true">
    <rosparam command="load" file="$(arg config_file)"/>
    <param name="osmag_file" value="$(arg map_file)"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="model_dir" value="$(arg model_dir)"/>
    <param name="cache_dir" value="$(arg cache_dir)"/>
    <param name="chat/base_url" value="$(arg base_url)"/>
    <param name="chat/model" value="$(arg model)"/>
    <param name="chat/api_key_env" value="$(arg api_key_env)"/>
    <param name="chat/api_key_file" value="$(arg api_key_file)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
</launch>
