<!-- On-line object detection action server (docs/detection.md):
       roslaunch osmag_llm detection.launch
       roslaunch osmag_llm detection.launch detector:=yolo_world yolo_weights:=/opt/models/yolov8s-worldv2.pt
                 clip_model:=/opt/models/ViT-B-32.pt verifier:=openai base_url:=http://localhost:8000/v1
                 model:=Qwen2.5-VL-7B-Instruct
       roslaunch osmag_llm detection.launch detector:=owl owl_model_dir:=/opt/models/owlv2-base-patch16-ensemble
     Serves detect_object (osmag_llm/DetectObjectAction); publishes detection_server/debug_image. -->
<launch>
  <arg name="config_file" default="$(find osmag_llm)/config/detection.yaml"/>
  <arg name="detector" default="yolo_world"/>   <!-- yolo_world | owl | dinox | vlm_grounding | ground_truth -->
  <arg name="verifier" default="openai"/>       <!-- openai | none | ground_truth -->
  <arg name="head" default="auto"/>             <!-- auto | point_head | trajectory | base | none -->
  <arg name="yolo_weights" default=""/>
  <arg name="clip_model" default=""/>
  <arg name="owl_model_dir" default=""/>
  <arg name="device" default="cpu"/>
  <arg name="base_url" default="https://api.openai.com/v1"/>
  <arg name="model" default="gpt-4o-mini"/>
  <arg name="api_key_env" default="OPENAI_API_KEY"/>
  <arg name="api_key_file" default="$(optenv HOME /root)/.config/osmag_llm/api_key"/>   <!-- mode 0600 -->
  <arg name="output" default="screen"/>

  <node pkg="osmag_llm" type="detection_server" name="detection_server" output="$(arg output)" required="true">
    <rosparam command="load" file="$(arg config_file)"/>
    <param name="detector/backend" value="$(arg detector)"/>
    <param name="verifier/backend" value="$(arg verifier)"/>
    <param name="head/interface" value="$(arg head)"/>
    <param name="detector/yolo_world/weights" value="$(arg yolo_weights)"/>
    <param name="detector/yolo_world/clip_model" value="$(arg clip_model)"/>
    <param name="detector/yolo_world/device" value="$(arg device)"/>
    <param name="detector/owl/model_dir" value="$(arg owl_model_dir)"/>
    <param name="detector/owl/device" value="$(arg device)"/>
    <param name="verifier/openai/base_url" value="$(arg base_url)"/>
    <param name="verifier/openai/model" value="$(arg model)"/>
    <param name="verifier/openai/api_key_env" value="$(arg api_key_env)"/>
    <param name="verifier/openai/api_key_file" value="$(arg api_key_file)"/>
  </node>
</launch>
