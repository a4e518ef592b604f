cmake_minimum_required(VERSION 3.0.2)
project(osmag_llm)

# The repository's real directory. The catkin workspace in .ws/ links the package's entries one by one
# (tools/setup.sh), so CMAKE_CURRENT_SOURCE_DIR is the link directory there; ../shared (real maps beside the
# repository, as in CI) is found from the real directory.
get_filename_component(OSMAG_REPO_DIR "${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt" REALPATH)
get_filename_component(OSMAG_REPO_DIR "${OSMAG_REPO_DIR}" DIRECTORY)

# The robot runs Ubuntu 20.04 / Noetic (gcc 9): keep the code C++14.
set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# The message lists and the cmake/ fragments are globbed at configure time: re-check these
# globs at every build and re-run CMake when a file was added or removed (even when the
# directory did not exist at the last configure).
if(NOT CMAKE_VERSION VERSION_LESS 3.12)
  file(GLOB _osmag_watched CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg ${CMAKE_CURRENT_SOURCE_DIR}/srv/*.srv
    ${CMAKE_CURRENT_SOURCE_DIR}/action/*.action ${CMAKE_CURRENT_SOURCE_DIR}/cmake/*.cmake)
endif()

## ---------------------------------------------------------------- ROS packages
set(_osmag_catkin_components
  roscpp rospy
  std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs visualization_msgs
  trajectory_msgs move_base_msgs actionlib actionlib_msgs
  tf2 tf2_ros tf2_geometry_msgs
  message_generation message_filters
  pluginlib image_geometry cv_bridge pcl_conversions)
if(CATKIN_ENABLE_TESTING)
  list(APPEND _osmag_catkin_components rostest)
endif()
find_package(catkin REQUIRED COMPONENTS ${_osmag_catkin_components})

# Optional ROS packages (Debian 12 does not package them). Fragments test these bools.
set(OSMAG_OPTIONAL_INCLUDE_DIRS)
foreach(_opt costmap_2d nav_core control_msgs)
  string(TOUPPER ${_opt} _OPT)
  find_package(${_opt} QUIET)
  if(${_opt}_FOUND)
    set(OSMAG_HAVE_${_OPT} TRUE)
    set(OSMAG_${_OPT}_INCLUDE_DIRS ${${_opt}_INCLUDE_DIRS})
    set(OSMAG_${_OPT}_LIBRARIES ${${_opt}_LIBRARIES})
    list(APPEND OSMAG_OPTIONAL_INCLUDE_DIRS ${${_opt}_INCLUDE_DIRS})
  else()
    set(OSMAG_HAVE_${_OPT} FALSE)
    set(OSMAG_${_OPT}_INCLUDE_DIRS)
    set(OSMAG_${_OPT}_LIBRARIES)
    message(STATUS "osmag_llm: ${_opt} not found: the parts that need it are not built")
  endif()
endforeach()

## ---------------------------------------------------------------- system libraries
# Each one sets OSMAG_<NAME>_INCLUDE_DIRS and OSMAG_<NAME>_LIBRARIES for the fragments.
set(_osmag_missing)

find_package(Eigen3 QUIET)
if(Eigen3_FOUND OR EIGEN3_FOUND)
  if(EIGEN3_INCLUDE_DIRS)
    set(OSMAG_EIGEN3_INCLUDE_DIRS ${EIGEN3_INCLUDE_DIRS})
  else()
    set(OSMAG_EIGEN3_INCLUDE_DIRS ${EIGEN3_INCLUDE_DIR})
  endif()
  set(OSMAG_EIGEN3_LIBRARIES)
  if(EIGEN3_VERSION_STRING)
    set(_osmag_eigen_status "Eigen3 ${EIGEN3_VERSION_STRING}")
  else()
    set(_osmag_eigen_status "Eigen3 ${Eigen3_VERSION}")
  endif()
else()
  list(APPEND _osmag_missing "Eigen3 (libeigen3-dev)")
endif()

find_package(OpenCV QUIET)
if(OpenCV_FOUND)
  set(OSMAG_OPENCV_INCLUDE_DIRS ${OpenCV_INCLUDE_DIRS})
  set(OSMAG_OPENCV_LIBRARIES ${OpenCV_LIBS})
else()
  list(APPEND _osmag_missing "OpenCV (libopencv-dev)")
endif()

find_package(PCL QUIET COMPONENTS common io filters kdtree search sample_consensus segmentation)
if(PCL_FOUND)
  set(OSMAG_PCL_INCLUDE_DIRS ${PCL_INCLUDE_DIRS})
  set(OSMAG_PCL_LIBRARIES ${PCL_LIBRARIES})
  set(OSMAG_PCL_DEFINITIONS ${PCL_DEFINITIONS})
else()
  list(APPEND _osmag_missing "PCL (libpcl-dev)")
endif()

find_package(octomap QUIET)
if(octomap_FOUND OR OCTOMAP_FOUND)
  set(OSMAG_OCTOMAP_INCLUDE_DIRS ${OCTOMAP_INCLUDE_DIRS})
  set(OSMAG_OCTOMAP_LIBRARIES ${OCTOMAP_LIBRARIES})
else()
  list(APPEND _osmag_missing "octomap (liboctomap-dev)")
endif()

# GeographicLib ships different (or no) CMake configs on Debian 12 and Ubuntu 20.04, so look for
# the header and the library directly.
find_path(OSMAG_GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/Geodesic.hpp)
# libGeographicLib (2.x, Debian 12) or libGeographic (1.x, Ubuntu 20.04)
find_library(OSMAG_GEOGRAPHICLIB_LIBRARY NAMES GeographicLib Geographic)
if(OSMAG_GEOGRAPHICLIB_INCLUDE_DIR AND OSMAG_GEOGRAPHICLIB_LIBRARY)
  set(OSMAG_GEOGRAPHICLIB_INCLUDE_DIRS ${OSMAG_GEOGRAPHICLIB_INCLUDE_DIR})
  set(OSMAG_GEOGRAPHICLIB_LIBRARIES ${OSMAG_GEOGRAPHICLIB_LIBRARY})
else()
  list(APPEND _osmag_missing "GeographicLib (libgeographiclib-dev / libgeographic-dev)")
endif()

if(_osmag_missing)
  string(REPLACE ";" ", " _osmag_missing_str "${_osmag_missing}")
  message(FATAL_ERROR "osmag_llm: missing system libraries: ${_osmag_missing_str}. "
    "Run tools/setup.sh (Debian) or rosdep install --from-paths . --ignore-src -y (Ubuntu).")
endif()

## ---------------------------------------------------------------- messages
# No file lists: every .msg / .srv / .action file present is generated.
if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/msg)
  file(GLOB _osmag_msgs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg)
  if(_osmag_msgs)
    add_message_files(DIRECTORY msg)
  endif()
endif()
if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/srv)
  file(GLOB _osmag_srvs ${CMAKE_CURRENT_SOURCE_DIR}/srv/*.srv)
  if(_osmag_srvs)
    add_service_files(DIRECTORY srv)
  endif()
endif()
if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/action)
  file(GLOB _osmag_actions ${CMAKE_CURRENT_SOURCE_DIR}/action/*.action)
  if(_osmag_actions)
    add_action_files(DIRECTORY action)
  endif()
endif()

## Python package src/osmag_llm (setup.py)
catkin_python_setup()

generate_messages(DEPENDENCIES
  std_msgs geometry_msgs sensor_msgs nav_msgs actionlib_msgs visualization_msgs)

## ---------------------------------------------------------------- catkin package
set(_osmag_export_include)
if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include)
  set(_osmag_export_include include)
endif()
catkin_package(
  INCLUDE_DIRS ${_osmag_export_include}
  CATKIN_DEPENDS message_runtime roscpp rospy std_msgs std_srvs geometry_msgs sensor_msgs
    nav_msgs visualization_msgs actionlib_msgs)

include_directories(${_osmag_export_include} ${catkin_INCLUDE_DIRS} ${OSMAG_OPTIONAL_INCLUDE_DIRS})
include_directories(SYSTEM
  ${OSMAG_EIGEN3_INCLUDE_DIRS} ${OSMAG_OPENCV_INCLUDE_DIRS} ${OSMAG_PCL_INCLUDE_DIRS}
  ${OSMAG_OCTOMAP_INCLUDE_DIRS} ${OSMAG_GEOGRAPHICLIB_INCLUDE_DIRS})

# Every C++ target that includes the generated headers should
#   add_dependencies(<target> ${OSMAG_MSG_DEPS})
set(OSMAG_MSG_DEPS ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

# pluginlib description files exported in package.xml (written by the plugin parts).
foreach(_xml costmap_plugins.xml bgp_plugins.xml)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_xml})
    install(FILES ${_xml} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  endif()
endforeach()

function(_osmag_yesno var out)
  if(${var})
    set(${out} yes PARENT_SCOPE)
  else()
    set(${out} no PARENT_SCOPE)
  endif()
endfunction()
_osmag_yesno(OSMAG_HAVE_COSTMAP_2D _c)
_osmag_yesno(OSMAG_HAVE_NAV_CORE _n)
_osmag_yesno(OSMAG_HAVE_CONTROL_MSGS _m)
message(STATUS "osmag_llm: optional costmap_2d=${_c} nav_core=${_n} control_msgs=${_m}; "
  "${_osmag_eigen_status}, OpenCV ${OpenCV_VERSION}, PCL ${PCL_VERSION}, octomap ${octomap_VERSION}, "
  "GeographicLib ${OSMAG_GEOGRAPHICLIB_LIBRARY}")

## ---------------------------------------------------------------- build-system smoke tests
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test_smoke test/cpp/test_smoke.cpp)
  if(TARGET ${PROJECT_NAME}_test_smoke)
    add_dependencies(${PROJECT_NAME}_test_smoke ${OSMAG_MSG_DEPS})
    target_link_libraries(${PROJECT_NAME}_test_smoke ${catkin_LIBRARIES})
  endif()
  add_rostest(test/rostest/smoke.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
endif()

## ---------------------------------------------------------------- parts
# Each part of the project adds its own targets (libraries, nodes, gtests, rostests) in
# cmake/<part>.cmake. See docs/building.md.
file(GLOB _part_cmake ${CMAKE_CURRENT_SOURCE_DIR}/cmake/*.cmake)
foreach(f ${_part_cmake})
  include(${f})
endforeach()
