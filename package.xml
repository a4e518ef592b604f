<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>osmag_llm</name>
  <version>0.1.0</version>
  <description>
    LLM-guided object search on an osmAG (OpenStreetMap area graph) map: the map model,
    room / object retrieval by an LLM or an offline retriever, costmap rasterization,
    area-graph planning and object detection with VLM verification, as ROS 1 nodes.
  </description>
  <maintainer email="osmag-llm@example.com">osmag_llm maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- ROS packages -->
  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>message_filters</depend>
  <depend>image_geometry</depend>
  <depend>cv_bridge</depend>
  <depend>pcl_conversions</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <!-- Optional at build time (Debian 12 does not package them): CMakeLists.txt looks for
       them with find_package(... QUIET) and builds the plugin / controller parts only when
       found. They are declared so rosdep installs them on Ubuntu + Noetic and so pluginlib
       discovers this package's exports below. -->
  <depend>costmap_2d</depend>
  <depend>nav_core</depend>
  <depend>control_msgs</depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- System libraries (rosdep keys) -->
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>libpcl-all-dev</depend>
  <depend>liboctomap-dev</depend>
  <depend>zlib</depend>
  <depend>geographiclib</depend>
  <!-- headers for the map model's compiled Python module (optional: built when found) -->
  <build_depend>python3-dev</build_depend>

  <!-- Python libraries used by the ROS-free core (src/osmag_llm) -->
  <exec_depend>python3-lxml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-jsonschema</exec_depend>
  <!-- monitoring (docs/monitoring.md): evaluation plots (the plots / png options of osmag eval and
       eval_sim_search) and rviz (sim_demo.launch rviz:=true, monitor.launch, tools/rviz_check.sh; optional on
       Debian: not in tools/debian_packages.txt) -->
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-venv</test_depend>

  <export>
    <costmap_2d plugin="${prefix}/costmap_plugins.xml"/>
    <nav_core plugin="${prefix}/bgp_plugins.xml"/>
  </export>
</package>
