# Monitoring (issue 16, docs/monitoring.md): the rospy node search_monitor, the rviz configs, and the rostest that
# every display of rviz/osmag.rviz is fed by the simulated stack.  The name sorts after navigation.cmake and
# render.cmake (CMakeLists.txt includes cmake/*.cmake in name order): their targets decide the rostest's args.
catkin_install_python(PROGRAMS scripts/search_monitor
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  set(_osmag_rviz_args)
  if(NOT TARGET osmag_navigator)
    list(APPEND _osmag_rviz_args navigator:=false)
  endif()
  if(NOT TARGET osmag_map_server)
    list(APPEND _osmag_rviz_args map_server:=false)
  endif()
  if(_osmag_rviz_args)
    add_rostest(test/rostest/rviz_topics.test ARGS ${_osmag_rviz_args} DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  else()
    add_rostest(test/rostest/rviz_topics.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  endif()
endif()
