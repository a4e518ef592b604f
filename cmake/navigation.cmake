# Navigation on osmAG (issue 7; docs/navigation.md):
#   osmag_planner          ROS-free library: CostGrid, A*, hierarchical + multi-level planners, approach poses,
#                          OctoMap obstacle overlay, pure pursuit
#   osmag_planner_map      adapters osmag::Map -> RouteGraph and rasterizer -> NavGrid (needs osmag_map; the
#                          rasterizer part only when target osmag_rasterizer exists, checked at generate time)
#   osmag_plan             CLI behind `osmag plan` (lib/osmag_llm/osmag_plan)
#   osmag_navigator        node: move_base_msgs/MoveBaseAction server `move_base`, ~make_plan, osmag/approach_pose
#   osmag_global_planner   nav_core plugin osmag_llm/OsmagGlobalPlanner (only when nav_core is found)
#   gtests, rostests, bench binary osmag_bench_planner.
# Included by CMakeLists.txt after catkin_package(); fragments are included in name order, so render.cmake comes
# after this one: the rasterizer is linked by name through $<TARGET_EXISTS:...>.

set(_nav_dir ${CMAKE_CURRENT_SOURCE_DIR}/src/lib/planner)

# ---------------------------------------------------------------- ROS-free core
add_library(osmag_planner STATIC
  ${_nav_dir}/cost_grid.cpp
  ${_nav_dir}/astar.cpp
  ${_nav_dir}/costmap_mirror.cpp
  ${_nav_dir}/route_graph.cpp
  ${_nav_dir}/door_fields.cpp
  ${_nav_dir}/hierarchical_planner.cpp
  ${_nav_dir}/route_heuristic.cpp
  ${_nav_dir}/multi_level_planner.cpp
  ${_nav_dir}/level_hops.cpp
  ${_nav_dir}/goal_loop.cpp
  ${_nav_dir}/path_lengths.cpp
  ${_nav_dir}/approach_pose.cpp
  ${_nav_dir}/obstacle_overlay.cpp
  ${_nav_dir}/pure_pursuit.cpp)
set_target_properties(osmag_planner PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(osmag_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(osmag_planner SYSTEM PUBLIC ${OSMAG_OCTOMAP_INCLUDE_DIRS})
target_link_libraries(osmag_planner PUBLIC osmag_core ${OSMAG_OCTOMAP_LIBRARIES})
target_compile_options(osmag_planner PRIVATE -Wall -Wextra)
install(TARGETS osmag_planner
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/osmag_llm/planner DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/osmag_llm)

set(_nav_have_map FALSE)
if(TARGET osmag_map)
  set(_nav_have_map TRUE)
  add_library(osmag_planner_map STATIC
    ${_nav_dir}/adapters/map_adapter.cpp
    ${_nav_dir}/adapters/render_adapter.cpp)
  set_target_properties(osmag_planner_map PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(osmag_planner_map PUBLIC osmag_planner osmag_map
    $<$<TARGET_EXISTS:osmag_rasterizer>:osmag_rasterizer>)
  target_compile_definitions(osmag_planner_map PUBLIC
    $<$<TARGET_EXISTS:osmag_rasterizer>:OSMAG_HAVE_RASTERIZER=1>)
  target_compile_options(osmag_planner_map PRIVATE -Wall -Wextra)

  # ---------------------------------------------------------------- CLI
  add_executable(osmag_plan src/tools/osmag_plan.cpp)
  target_link_libraries(osmag_plan osmag_planner_map ${OSMAG_OPENCV_LIBRARIES})
  target_compile_options(osmag_plan PRIVATE -Wall -Wextra)

  # ---------------------------------------------------------------- node
  add_executable(osmag_navigator src/nodes/osmag_navigator.cpp src/nodes/navigator_grid.cpp
    src/nodes/navigator_goals.cpp)
  add_dependencies(osmag_navigator ${OSMAG_MSG_DEPS})
  target_link_libraries(osmag_navigator osmag_planner_map ${catkin_LIBRARIES})
  target_compile_options(osmag_navigator PRIVATE -Wall -Wextra)

  # ---------------------------------------------------------------- benchmark (bench/run_bench_planner.sh)
  add_executable(osmag_bench_planner bench/bench_planner.cpp)
  target_link_libraries(osmag_bench_planner osmag_planner_map)

  install(TARGETS osmag_plan osmag_navigator osmag_bench_planner
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

else()
  message(WARNING "osmag_llm: target osmag_map missing: osmag_plan and osmag_navigator are not built")
endif()

# ---------------------------------------------------------------- nav_core plugin
if(OSMAG_HAVE_NAV_CORE AND OSMAG_HAVE_COSTMAP_2D)
  add_library(osmag_global_planner SHARED src/plugins/osmag_global_planner.cpp)
  add_dependencies(osmag_global_planner ${OSMAG_MSG_DEPS})
  if(TARGET osmag_planner_map)
    target_link_libraries(osmag_global_planner osmag_planner_map
      ${OSMAG_NAV_CORE_LIBRARIES} ${OSMAG_COSTMAP_2D_LIBRARIES} ${catkin_LIBRARIES})
  else()
    message(WARNING "osmag_llm: osmag_planner_map missing: OsmagGlobalPlanner is not built")
  endif()
  # the navigation headers are not warning-clean under -Wextra: include them as system headers
  target_include_directories(osmag_global_planner SYSTEM PRIVATE
    ${OSMAG_NAV_CORE_INCLUDE_DIRS} ${OSMAG_COSTMAP_2D_INCLUDE_DIRS})
  target_compile_options(osmag_global_planner PRIVATE -Wall -Wextra)
  install(TARGETS osmag_global_planner
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  # the same pairs with navfn and global_planner through makePlan, when the navigation stack is there
  find_package(navfn QUIET)
  find_package(global_planner QUIET)
  if(navfn_FOUND AND global_planner_FOUND AND TARGET osmag_planner_map)
    add_executable(osmag_bench_planner_navfn bench/bench_planner_navfn.cpp)
    add_dependencies(osmag_bench_planner_navfn ${OSMAG_MSG_DEPS})
    target_include_directories(osmag_bench_planner_navfn SYSTEM PRIVATE
      ${navfn_INCLUDE_DIRS} ${global_planner_INCLUDE_DIRS} ${OSMAG_NAV_CORE_INCLUDE_DIRS}
      ${OSMAG_COSTMAP_2D_INCLUDE_DIRS})
    target_link_libraries(osmag_bench_planner_navfn osmag_global_planner osmag_planner_map ${navfn_LIBRARIES}
      ${global_planner_LIBRARIES} ${OSMAG_COSTMAP_2D_LIBRARIES} ${catkin_LIBRARIES})
  endif()
else()
  message(STATUS "osmag_llm: nav_core/costmap_2d not found: the OsmagGlobalPlanner plugin is not built")
endif()

catkin_install_python(PROGRAMS scripts/osmag_kinematic_base
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/level_change_operator DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES launch/osmag_navigator.launch launch/fetch_nav.launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)
install(FILES config/osmag_navigator.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES config/fetch/move_base_osmag.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config/fetch)

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  foreach(_t test_planner test_planner_hierarchical test_planner_fields test_planner_costmap test_planner_approach
             test_overlay test_level_hops test_goal_loop)
    catkin_add_gtest(osmag_${_t} test/cpp/${_t}.cpp WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    if(TARGET osmag_${_t})
      target_link_libraries(osmag_${_t} osmag_planner)
    endif()
  endforeach()
  if(_nav_have_map)
    catkin_add_gtest(osmag_test_planner_maps test/cpp/test_planner_maps.cpp
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    if(TARGET osmag_test_planner_maps)
      target_link_libraries(osmag_test_planner_maps osmag_planner_map)
      target_compile_definitions(osmag_test_planner_maps PRIVATE OSMAG_PACKAGE_DIR="${OSMAG_REPO_DIR}")
    endif()
    add_rostest(test/rostest/navigator.test DEPENDENCIES osmag_navigator ${PROJECT_NAME}_generate_messages)
    add_rostest(test/rostest/navigator_blocked.test DEPENDENCIES osmag_navigator ${PROJECT_NAME}_generate_messages)
    # whole stack in simulation: a goal on another level through the elevator (sim ChangeLevel, map server)
    add_rostest(test/rostest/sim_level_change.test
      DEPENDENCIES osmag_navigator osmag_map_server ${PROJECT_NAME}_generate_messages)
    # whole stack in simulation: a search that changes level (executive ChangeLevel client, elevator, level 2)
    add_rostest(test/rostest/sim_search_levels.test
      DEPENDENCIES osmag_navigator osmag_map_server ${PROJECT_NAME}_generate_messages)
    add_rostest(test/rostest/level_change_operator.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
    # skips (reported as skipped) when move_base or the plugin is not available
    if(TARGET osmag_global_planner)
      add_rostest(test/rostest/navigator_move_base.test
        DEPENDENCIES osmag_navigator osmag_global_planner ${PROJECT_NAME}_generate_messages)
    else()
      add_rostest(test/rostest/navigator_move_base.test DEPENDENCIES osmag_navigator ${PROJECT_NAME}_generate_messages)
    endif()
  endif()
endif()
