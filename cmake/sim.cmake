# Simulator, search executive and the simulated demo (docs/simulator.md, docs/executive.md): the rospy nodes
# osmag_sim and search_executive, the demo script run_sim_demo, their configs and launch files, and the rostests
# of the whole stack in simulation.
catkin_install_python(PROGRAMS scripts/osmag_sim
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config/sim DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES launch/sim.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)
catkin_install_python(PROGRAMS scripts/search_executive
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES config/executive.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES launch/search_executive.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)
catkin_install_python(PROGRAMS scripts/run_sim_demo
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES launch/sim_demo.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)

if(CATKIN_ENABLE_TESTING)
  # The full-stack rostest needs osmag_navigator (issue 7) and uses osmag_map_server (issue 4) when they are built;
  # without the navigator its test node reports the cases skipped, with the reason.  sim_search_waypoints.test runs
  # the same cases with a stand-in move_base, so the rest of the stack is tested everywhere.
  set(_osmag_sim_args)
  if(NOT TARGET osmag_navigator)
    list(APPEND _osmag_sim_args navigator:=false)
    message(STATUS "osmag_llm: osmag_navigator is not built: test/rostest/sim_search.test reports its cases skipped")
  endif()
  if(NOT TARGET osmag_map_server)
    list(APPEND _osmag_sim_args map_server:=false)
  endif()
  if(_osmag_sim_args)
    add_rostest(test/rostest/sim_search.test ARGS ${_osmag_sim_args} DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  else()
    add_rostest(test/rostest/sim_search.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  endif()
  # sim_cold_start.test: the executive alone, the rest of the system started late (SYSTEM_UNAVAILABLE, operator goal)
  add_rostest(test/rostest/sim_cold_start.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  # sim_search_rounds.test: the search past the first answer (rounds, sweep, budget, on the way, observations)
  if(TARGET osmag_map_server)
    add_rostest(test/rostest/sim_search_waypoints.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
    add_rostest(test/rostest/sim_search_rounds.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  else()
    add_rostest(test/rostest/sim_search_waypoints.test ARGS map_server:=false
      DEPENDENCIES ${PROJECT_NAME}_generate_messages)
    add_rostest(test/rostest/sim_search_rounds.test ARGS map_server:=false
      DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  endif()
endif()
