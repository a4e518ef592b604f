# osmAG map model (C++): library osmag_map, tool osmag_dump, gtests, benchmark, optional fuzzer.
# Included by the top-level CMakeLists.txt (after catkin_package()).  See docs/cpp_map_model.md.
#
# Options:
#   OSMAG_SANITIZE=ON  AddressSanitizer + UndefinedBehaviorSanitizer for every target of the package
#   OSMAG_FUZZ=ON      also build the libFuzzer target osmag_fuzz_parser with clang (OSMAG_FUZZ_CLANG, default
#                      clang++-14 / clang++; Debian: apt-get install clang-14 libclang-rt-14-dev)

option(OSMAG_SANITIZE "Build the whole package with -fsanitize=address,undefined" OFF)
option(OSMAG_FUZZ "Build the libFuzzer target osmag_fuzz_parser (needs clang)" OFF)

if(OSMAG_SANITIZE)
  # CMAKE_<LANG>_FLAGS and the linker flags are read when the build system is generated, with the value they
  # have at the end of this directory: so they reach the targets defined before this fragment too.
  set(_osmag_san "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
  string(APPEND CMAKE_C_FLAGS " ${_osmag_san}")
  string(APPEND CMAKE_CXX_FLAGS " ${_osmag_san}")
  string(APPEND CMAKE_EXE_LINKER_FLAGS " -fsanitize=address,undefined")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " -fsanitize=address,undefined")
  string(APPEND CMAKE_MODULE_LINKER_FLAGS " -fsanitize=address,undefined")
  message(STATUS "osmag_llm: OSMAG_SANITIZE=ON (ASan + UBSan for the whole package)")
endif()

set(_osmag_map_dir ${CMAKE_CURRENT_SOURCE_DIR}/src/lib/map)
set(OSMAG_MAP_SOURCES
  ${_osmag_map_dir}/canonical.cpp
  ${_osmag_map_dir}/errors.cpp
  ${_osmag_map_dir}/geo.cpp
  ${_osmag_map_dir}/geometry.cpp
  ${_osmag_map_dir}/loader.cpp
  ${_osmag_map_dir}/model.cpp
  ${_osmag_map_dir}/observations.cpp
  ${_osmag_map_dir}/resolve.cpp
  ${_osmag_map_dir}/semantic_nodes.cpp
  ${_osmag_map_dir}/stable_id.cpp
  ${_osmag_map_dir}/warnings.cpp
  ${_osmag_map_dir}/xml_doc.cpp
  ${_osmag_map_dir}/xml_io.cpp
  ${_osmag_map_dir}/xml_namespaces.cpp
  ${_osmag_map_dir}/xml_prescan.cpp)

# osmag_core: what the map model and the planner share without the planner linking the map model: level
# matching (levels.cpp) on Python's float() rules (pycompat.cpp). The polygon formulas are header-only
# (include/osmag_llm/map/polygon_ops.h).
set(OSMAG_CORE_SOURCES ${_osmag_map_dir}/levels.cpp ${_osmag_map_dir}/pycompat.cpp)
add_library(osmag_core STATIC ${OSMAG_CORE_SOURCES})
set_target_properties(osmag_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(osmag_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(osmag_core PRIVATE -Wall -Wextra)

# Static and position independent: links into executables and into plugin shared libraries alike.
add_library(osmag_map STATIC ${OSMAG_MAP_SOURCES})
set_target_properties(osmag_map PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(osmag_map PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(osmag_map SYSTEM PUBLIC ${OSMAG_GEOGRAPHICLIB_INCLUDE_DIRS})
target_link_libraries(osmag_map PUBLIC osmag_core ${OSMAG_GEOGRAPHICLIB_LIBRARIES})
target_compile_options(osmag_map PRIVATE -Wall -Wextra)

add_executable(osmag_dump src/tools/osmag_dump.cpp)
target_link_libraries(osmag_dump osmag_map)

add_executable(osmag_bench_map_parse bench/bench_map_parse.cpp)
target_link_libraries(osmag_bench_map_parse osmag_map)

# osmag_map_native (src/lib/map/py_native.cpp, py_native_twins.cpp): a CPython extension module through which the
# Python map model uses this library's XML reader and stable ids, and compiled twins of two of its own functions
# (src/osmag_llm/map/native.py finds it beside the binaries). Built for the interpreter catkin uses
# (PYTHON_EXECUTABLE: /usr/bin/python3) when its headers are installed (python3-dev), and for each interpreter in
# OSMAG_NATIVE_PYTHONS (tools/setup.sh: the Python 3.8 venv of the tests). Without it the Python model is the same,
# a second or two slower on a large map (lxml and pure Python).
set(OSMAG_NATIVE_PYTHONS "" CACHE STRING "more Python interpreters to build the osmag_map_native module for")
function(_osmag_native_module python target)
  execute_process(COMMAND ${python} -c
      "import sysconfig; print(sysconfig.get_paths()['include']); print(sysconfig.get_config_var('EXT_SUFFIX'))"
    OUTPUT_VARIABLE cfg OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0)
    string(REPLACE "\n" ";" cfg "${cfg}")
    list(GET cfg 0 inc)
    list(GET cfg 1 suffix)
  endif()
  if(NOT rc EQUAL 0 OR NOT EXISTS "${inc}/Python.h")
    message(STATUS "osmag_llm: no Python headers for '${python}' (python3-dev): its map model reads through lxml "
      "alone")
    return()
  endif()
  add_library(${target} MODULE ${_osmag_map_dir}/py_native.cpp ${_osmag_map_dir}/py_native_twins.cpp)
  target_include_directories(${target} PRIVATE ${_osmag_map_dir})
  target_include_directories(${target} SYSTEM PRIVATE ${inc})
  target_link_libraries(${target} osmag_map)
  # -ffp-contract=off: the twins must round as Python does, with no multiply-add fused (aarch64 fuses by default)
  target_compile_options(${target} PRIVATE -Wall -Wextra -ffp-contract=off)
  # the file is named for its interpreter (osmag_map_native.cpython-311-x86_64-linux-gnu.so): no other
  # interpreter loads it
  set_target_properties(${target} PROPERTIES OUTPUT_NAME osmag_map_native PREFIX "" SUFFIX "${suffix}"
    LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS ${target} LIBRARY DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  message(STATUS "osmag_llm: map model module for ${python} (osmag_map_native${suffix})")
endfunction()
if(PYTHON_EXECUTABLE)
  _osmag_native_module(${PYTHON_EXECUTABLE} osmag_map_native)
endif()
set(_osmag_k 0)
foreach(_py ${OSMAG_NATIVE_PYTHONS})
  math(EXPR _osmag_k "${_osmag_k} + 1")
  _osmag_native_module(${_py} osmag_map_native_${_osmag_k})
endforeach()

install(TARGETS osmag_core osmag_map
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS osmag_dump osmag_bench_map_parse
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/osmag_llm/map DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/osmag_llm)
install(FILES include/osmag_llm/osmag_map.h DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/osmag_llm)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(osmag_test_map_model
    test/cpp/test_map_vectors.cpp
    test/cpp/test_map_errors.cpp
    test/cpp/test_map_units.cpp
    test/cpp/test_map_graph.cpp
    test/cpp/test_map_observations.cpp
    test/cpp/test_map_reader.cpp
    test/cpp/test_map_main.cpp)
  if(TARGET osmag_test_map_model)
    target_link_libraries(osmag_test_map_model osmag_map)
    target_include_directories(osmag_test_map_model PRIVATE ${_osmag_map_dir})
    target_compile_definitions(osmag_test_map_model PRIVATE
      OSMAG_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
      OSMAG_SHARED_MAPS_DIR="${OSMAG_REPO_DIR}/../shared/maps"
      OSMAG_DEMO_MAP="${CMAKE_CURRENT_SOURCE_DIR}/maps/demo_building.osm")
  endif()
endif()

if(OSMAG_FUZZ)
  # The fuzzer needs clang's libFuzzer runtime; the package itself may be built with gcc, so the target is one
  # clang command over the library sources (not part of the normal build).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(_osmag_fuzz_cxx_default ${CMAKE_CXX_COMPILER})
  else()
    find_program(_osmag_fuzz_cxx_default NAMES clang++-14 clang++)
  endif()
  set(OSMAG_FUZZ_CLANG "${_osmag_fuzz_cxx_default}" CACHE FILEPATH "clang++ used for osmag_fuzz_parser")
  if(NOT OSMAG_FUZZ_CLANG)
    message(FATAL_ERROR "osmag_llm: OSMAG_FUZZ=ON needs clang++ (Debian: apt-get install clang-14 libclang-rt-14-dev)")
  endif()
  set(_osmag_fuzz_out ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/osmag_fuzz_parser)
  set(_osmag_fuzz_src ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/fuzz_map_parser.cpp)
  set(_osmag_fuzz_inc)
  foreach(_d ${CMAKE_CURRENT_SOURCE_DIR}/include ${_osmag_map_dir} ${OSMAG_GEOGRAPHICLIB_INCLUDE_DIRS})
    list(APPEND _osmag_fuzz_inc -I${_d})
  endforeach()
  add_custom_command(OUTPUT ${_osmag_fuzz_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}
    COMMAND ${OSMAG_FUZZ_CLANG} -std=c++14 -g -O1 -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=undefined ${_osmag_fuzz_inc} ${_osmag_fuzz_src} ${OSMAG_CORE_SOURCES} ${OSMAG_MAP_SOURCES}
            ${OSMAG_GEOGRAPHICLIB_LIBRARIES} -o ${_osmag_fuzz_out}
    DEPENDS ${_osmag_fuzz_src} ${OSMAG_CORE_SOURCES} ${OSMAG_MAP_SOURCES}
    COMMENT "clang libFuzzer target osmag_fuzz_parser"
    VERBATIM)
  add_custom_target(osmag_fuzz_parser ALL DEPENDS ${_osmag_fuzz_out})
  message(STATUS "osmag_llm: OSMAG_FUZZ=ON, osmag_fuzz_parser built with ${OSMAG_FUZZ_CLANG}")
endif()
