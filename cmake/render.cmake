# Rendering osmAG into occupancy grids (issue 4; docs/rendering.md):
#   osmag_rasterizer      ROS-free library: osmag::Rasterizer, fromMap(), map_server / PNG writers
#   osmag_render          CLI binary behind `osmag render` (lib/osmag_llm/osmag_render)
#   osmag_map_server      node: osmag/map, osmag/static_map, level / door / reload services, markers, static tf
#   osmag_costmap_layer   costmap_2d plugin osmag_llm/OsmagLayer (only when costmap_2d is found)
#   gtests, rostests and the benchmark binaries of bench/.
# Included by CMakeLists.txt after catkin_package() and after cmake/map_model.cmake (osmag_map).

find_package(ZLIB QUIET)
if(NOT ZLIB_FOUND)
  message(WARNING "osmag_llm: zlib (zlib1g-dev) not found: the rendering part is not built")
  return()
endif()
if(NOT TARGET osmag_map)
  message(WARNING "osmag_llm: target osmag_map missing: the rendering part is not built")
  return()
endif()

set(_render_dir ${CMAKE_CURRENT_SOURCE_DIR}/src/lib/render)

# ---------------------------------------------------------------- ROS-free library + CLI
add_library(osmag_rasterizer STATIC
  ${_render_dir}/rasterizer.cpp
  ${_render_dir}/raster_primitives.cpp
  ${_render_dir}/grid_spec.cpp
  ${_render_dir}/render_map.cpp
  ${_render_dir}/grid_io.cpp)
set_target_properties(osmag_rasterizer PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(osmag_rasterizer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(osmag_rasterizer SYSTEM PRIVATE ${ZLIB_INCLUDE_DIRS})
target_link_libraries(osmag_rasterizer PUBLIC osmag_map ${ZLIB_LIBRARIES})
target_compile_options(osmag_rasterizer PRIVATE -Wall -Wextra)

add_executable(osmag_render src/tools/osmag_render.cpp)
target_link_libraries(osmag_render osmag_rasterizer)
target_compile_options(osmag_render PRIVATE -Wall -Wextra)

# ---------------------------------------------------------------- map server node
add_executable(osmag_map_server src/nodes/osmag_map_server.cpp src/nodes/osmag_markers.cpp)
add_dependencies(osmag_map_server ${OSMAG_MSG_DEPS})
target_link_libraries(osmag_map_server osmag_rasterizer ${catkin_LIBRARIES})
target_compile_options(osmag_map_server PRIVATE -Wall -Wextra)

install(TARGETS osmag_rasterizer
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS osmag_render osmag_map_server
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES include/osmag_llm/rasterizer.h DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/osmag_llm)
install(DIRECTORY include/osmag_llm/render DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/osmag_llm)
install(FILES include/osmag_llm/ros/render_params.h include/osmag_llm/ros/map_markers.h  # roscpp helpers
  DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/osmag_llm/ros)
foreach(_d launch config rviz)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_d})
    install(DIRECTORY ${_d} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} OPTIONAL)
  endif()
endforeach()

# ---------------------------------------------------------------- costmap_2d layer plugin
if(OSMAG_HAVE_COSTMAP_2D)
  add_library(osmag_costmap_layer SHARED src/plugins/osmag_layer.cpp)
  add_dependencies(osmag_costmap_layer ${OSMAG_MSG_DEPS})
  target_link_libraries(osmag_costmap_layer osmag_rasterizer ${OSMAG_COSTMAP_2D_LIBRARIES} ${catkin_LIBRARIES})
  target_compile_options(osmag_costmap_layer PRIVATE -Wall)  # -Wextra floods with costmap_2d header warnings

  # dynamic_reconfigure for the layer, when found.  generate_dynamic_reconfigure_options() must run before
  # catkin_package() (CMakeLists.txt, not ours), so the .cfg generator is run the way that macro runs it.
  find_package(dynamic_reconfigure QUIET)
  if(dynamic_reconfigure_FOUND AND CATKIN_ENV)
    set(_cfg ${CMAKE_CURRENT_SOURCE_DIR}/cfg/OsmagLayer.cfg)
    set(_cfg_h ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}/osmag_llm/OsmagLayerConfig.h)
    set(_cfg_py ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}/cfg/OsmagLayerConfig.py)
    add_custom_command(OUTPUT ${_cfg_h} ${_cfg_py}
      COMMAND ${CATKIN_ENV} ${PYTHON_EXECUTABLE} ${_cfg} ${dynamic_reconfigure_BASE_DIR}
              ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}
              ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}/osmag_llm
              ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}
      DEPENDS ${_cfg}
      COMMENT "dynamic_reconfigure: OsmagLayerConfig.h from cfg/OsmagLayer.cfg")
    add_custom_target(osmag_layer_gencfg DEPENDS ${_cfg_h} ${_cfg_py})
    add_dependencies(osmag_costmap_layer osmag_layer_gencfg)
    target_include_directories(osmag_costmap_layer PRIVATE ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}
      ${dynamic_reconfigure_INCLUDE_DIRS})
    target_link_libraries(osmag_costmap_layer ${dynamic_reconfigure_LIBRARIES})
    target_compile_definitions(osmag_costmap_layer PRIVATE OSMAG_HAVE_DYNAMIC_RECONFIGURE=1)
    install(FILES ${_cfg_h} DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
    message(STATUS "osmag_llm: OsmagLayer costmap plugin built, with dynamic_reconfigure")
  else()
    message(STATUS "osmag_llm: OsmagLayer costmap plugin built, without dynamic_reconfigure (not found)")
  endif()
  install(TARGETS osmag_costmap_layer
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(FILES include/osmag_llm/osmag_layer.h DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/osmag_llm)
else()
  message(STATUS "osmag_llm: costmap_2d not found: the OsmagLayer costmap plugin is not built")
endif()

# ---------------------------------------------------------------- benchmarks (bench/, not run by make test)
add_executable(osmag_bench_render bench/bench_render.cpp)
target_link_libraries(osmag_bench_render osmag_rasterizer ${OSMAG_OPENCV_LIBRARIES})
if(OSMAG_HAVE_COSTMAP_2D)
  add_executable(osmag_bench_render_layer bench/bench_render_layer.cpp)
  add_dependencies(osmag_bench_render_layer osmag_costmap_layer)
  target_link_libraries(osmag_bench_render_layer osmag_costmap_layer osmag_rasterizer ${OSMAG_COSTMAP_2D_LIBRARIES}
    ${catkin_LIBRARIES})
endif()

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(osmag_test_rasterizer test/cpp/test_rasterizer.cpp test/cpp/test_rasterizer_passages.cpp)
  if(TARGET osmag_test_rasterizer)
    target_link_libraries(osmag_test_rasterizer osmag_rasterizer)
  endif()
  catkin_add_gtest(osmag_test_extent_index test/cpp/test_extent_index.cpp)  # the rasterizer's private box index
  if(TARGET osmag_test_extent_index)
    target_link_libraries(osmag_test_extent_index osmag_rasterizer)
    target_include_directories(osmag_test_extent_index PRIVATE ${_render_dir})
  endif()
  catkin_add_gtest(osmag_test_rasterizer_maps test/cpp/test_rasterizer_maps.cpp)
  if(TARGET osmag_test_rasterizer_maps)
    target_link_libraries(osmag_test_rasterizer_maps osmag_rasterizer)
    target_compile_definitions(osmag_test_rasterizer_maps PRIVATE
      OSMAG_SHARED_MAPS_DIR="${OSMAG_REPO_DIR}/../shared/maps"
      OSMAG_DEMO_MAP="${CMAKE_CURRENT_SOURCE_DIR}/maps/demo_building.osm"
      OSMAG_TEST_MAPS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data/maps"
      OSMAG_RENDER_PNG_DIR="${CMAKE_BINARY_DIR}/test_results/osmag_llm/render_png")
  endif()
  catkin_add_gtest(osmag_test_layer_readiness test/cpp/test_layer_readiness.cpp)  # OsmagLayer's isCurrent() rule
  add_rostest(test/rostest/map_server.test DEPENDENCIES osmag_map_server)
  add_rostest(test/rostest/map_server_levels.test DEPENDENCIES osmag_map_server)
  # starts move_base itself when move_base and the plugin are available, skips otherwise
  add_rostest(test/rostest/move_base_osmag.test DEPENDENCIES osmag_map_server)
  if(OSMAG_HAVE_COSTMAP_2D)
    add_rostest_gtest(osmag_test_osmag_layer test/rostest/osmag_layer.test test/cpp/test_osmag_layer.cpp)
    if(TARGET osmag_test_osmag_layer)
      target_link_libraries(osmag_test_osmag_layer osmag_costmap_layer osmag_rasterizer
        ${OSMAG_COSTMAP_2D_LIBRARIES} ${catkin_LIBRARIES})
      target_compile_definitions(osmag_test_osmag_layer PRIVATE
        OSMAG_DEMO_MAP="${CMAKE_CURRENT_SOURCE_DIR}/maps/demo_building.osm")
    endif()
  endif()
endif()
