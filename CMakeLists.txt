cmake_minimum_required(VERSION 3.22)
project(vertebra VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VERTEBRA_BUILD_TESTS "Build the unit and integration tests" ON)
option(VERTEBRA_BUILD_BENCH "Build vertebra-bench (Google Benchmark)" ON)
option(VERTEBRA_BUILD_SERVICE "Build the Fast DDS service layer (needs fastddsgen and fastrtps)" ON)
option(VERTEBRA_BUILD_FUZZERS "Build the libFuzzer harnesses in test/fuzz (needs clang)" OFF)
option(VERTEBRA_BUILD_SERVICE_TESTS "Build the service tests (with VERTEBRA_BUILD_SERVICE)" ON)
option(VERTEBRA_WERROR "Treat compiler warnings as errors (on in CI: tools/setup-and-test.sh)" OFF)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(urdfdom REQUIRED CONFIG PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/urdfdom/cmake)
# tinyxml2 (a urdfdom dependency) reads the URDF XML once more so that
# structural errors name the element.
find_package(tinyxml2 REQUIRED CONFIG)

# Directory where robot descriptions and problem files live; embedded as the
# default search path, overridable at run time with VERTEBRA_CONFIG_DIR.
set(VERTEBRA_SOURCE_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/config")
set(VERTEBRA_INSTALL_CONFIG_DIR "${CMAKE_INSTALL_FULL_DATADIR}/vertebra/config")

# ------------------------------------------------------------------- warnings
# One warnings target, linked by every library, tool, bench, test and fuzzer
# (build interface only: nothing of it is installed or exported). Generated
# code (fastddsgen output in the service library) is compiled without warnings
# (-w, see below): it is not ours to fix.
add_library(vertebra_warnings INTERFACE)
target_compile_options(vertebra_warnings INTERFACE -Wall -Wextra -Wshadow $<$<BOOL:${VERTEBRA_WERROR}>:-Werror>)

# ---------------------------------------------------------------- core library
# One library for the layers common -> model -> splines/terrain -> problem ->
# solver -> io/ik -> job. Each layer has a folder of the same name under
# include/vertebra and src (README, "Architecture"; test/layering/check_includes.py).
file(GLOB_RECURSE VERTEBRA_CORE_SOURCES CONFIGURE_DEPENDS
  src/common/*.cpp src/model/*.cpp src/splines/*.cpp src/terrain/*.cpp
  src/problem/*.cpp src/solver/*.cpp src/io/*.cpp src/ik/*.cpp src/job/*.cpp)
add_library(vertebra SHARED ${VERTEBRA_CORE_SOURCES})
add_library(vertebra::vertebra ALIAS vertebra)
target_include_directories(vertebra PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vertebra
  PUBLIC Eigen3::Eigen Ceres::ceres nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp tinyxml2::tinyxml2 ${urdfdom_LIBRARIES} ${CMAKE_DL_LIBS})
target_include_directories(vertebra PRIVATE ${urdfdom_INCLUDE_DIRS})
# DefaultConfigDir (robot_model_builder.cpp) finds the installed config from
# the library's own location: <libdir>/<this relative path>.
file(RELATIVE_PATH VERTEBRA_LIB_TO_CONFIG_DIR "${CMAKE_INSTALL_FULL_LIBDIR}" "${VERTEBRA_INSTALL_CONFIG_DIR}")
target_compile_definitions(vertebra PRIVATE
  VERTEBRA_SOURCE_CONFIG_DIR="${VERTEBRA_SOURCE_CONFIG_DIR}"
  VERTEBRA_INSTALL_CONFIG_DIR="${VERTEBRA_INSTALL_CONFIG_DIR}"
  VERTEBRA_LIB_TO_CONFIG_DIR="${VERTEBRA_LIB_TO_CONFIG_DIR}"
  VERTEBRA_BUILD_LIBRARY_DIR="$<TARGET_FILE_DIR:vertebra>")
target_link_libraries(vertebra PRIVATE $<BUILD_INTERFACE:vertebra_warnings>)
set_target_properties(vertebra PROPERTIES EXPORT_NAME vertebra)

# -------------------------------------------------------------------- service
# vertebra_service: request-reply over Fast DDS (include/vertebra/service,
# src/service). The wire types are the ROS 2 interface package
# idl/vertebra_msgs (plus the standard ROS 2 packages an action needs,
# idl/ros2_standard, unless a ROS 2 installation provides them),
# translated with rosidl's adapter and compiled by fastddsgen at build time into
# ${PROJECT_BINARY_DIR}/generated/interfaces (cmake/VertebraInterfaces.cmake);
# included as "vertebra_msgs/srv/<Name>PubSubTypes.h".
set(VERTEBRA_HAVE_SERVICE OFF)
if(VERTEBRA_BUILD_SERVICE)
  find_program(FASTDDSGEN_EXECUTABLE fastddsgen)
  find_package(fastcdr QUIET)
  find_package(fastrtps QUIET)
  # The Python that has rosidl_adapter (Debian python3-rosidl): /usr/bin first.
  find_program(VERTEBRA_ROSIDL_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(VERTEBRA_ROSIDL_PYTHON)
    execute_process(COMMAND ${VERTEBRA_ROSIDL_PYTHON} -c "import rosidl_adapter, rosidl_parser"
      RESULT_VARIABLE rosidl_missing OUTPUT_QUIET ERROR_QUIET)
    if(rosidl_missing)
      set(VERTEBRA_ROSIDL_PYTHON VERTEBRA_ROSIDL_PYTHON-NOTFOUND)
    endif()
  endif()
  if(FASTDDSGEN_EXECUTABLE AND fastrtps_FOUND AND fastcdr_FOUND AND VERTEBRA_ROSIDL_PYTHON)
    set(VERTEBRA_HAVE_SERVICE ON)
  else()
    message(WARNING "VERTEBRA_BUILD_SERVICE is ON but fastddsgen (${FASTDDSGEN_EXECUTABLE}), "
      "fastrtps (${fastrtps_FOUND}), fastcdr (${fastcdr_FOUND}) or a python3 with rosidl_adapter "
      "(python3-rosidl, python3-empy: ${VERTEBRA_ROSIDL_PYTHON}) was not found: the service layer is not built")
  endif()
endif()
if(VERTEBRA_HAVE_SERVICE)
  include(cmake/VertebraInterfaces.cmake)
  set(VERTEBRA_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
  set(VERTEBRA_INTERFACE_PACKAGES ${CMAKE_CURRENT_SOURCE_DIR}/idl/vertebra_msgs)
  foreach(std_package builtin_interfaces unique_identifier_msgs action_msgs)
    # A ROS 2 installation's share/<package> holds the package's .msg/.srv files.
    find_package(${std_package} QUIET)
    if(${std_package}_FOUND AND EXISTS ${${std_package}_DIR}/../msg)
      get_filename_component(std_dir ${${std_package}_DIR}/.. ABSOLUTE)
    else()
      set(std_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_standard/${std_package})
    endif()
    list(APPEND VERTEBRA_INTERFACE_PACKAGES ${std_dir})
  endforeach()
  vertebra_interfaces(VERTEBRA_IDL_SOURCES
    OUTPUT_DIR ${VERTEBRA_GENERATED_DIR}/interfaces
    PACKAGES ${VERTEBRA_INTERFACE_PACKAGES})
  file(GLOB VERTEBRA_SERVICE_SOURCES CONFIGURE_DEPENDS src/service/*.cpp)
  add_library(vertebra_service SHARED ${VERTEBRA_SERVICE_SOURCES} ${VERTEBRA_IDL_SOURCES})
  add_library(vertebra::vertebra_service ALIAS vertebra_service)
  target_include_directories(vertebra_service PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${VERTEBRA_GENERATED_DIR}/interfaces>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(vertebra_service PUBLIC vertebra fastrtps fastcdr PRIVATE yaml-cpp)
  target_compile_definitions(vertebra_service PRIVATE
    VERTEBRA_SOURCE_CONFIG_DIR="${VERTEBRA_SOURCE_CONFIG_DIR}"
    VERTEBRA_INSTALL_CONFIG_DIR="${VERTEBRA_INSTALL_CONFIG_DIR}")
  target_link_libraries(vertebra_service PRIVATE $<BUILD_INTERFACE:vertebra_warnings>)
  # fastddsgen's output (from rosidl's .idl): no warnings, so none can fail a -Werror build.
  set_source_files_properties(${VERTEBRA_IDL_SOURCES} PROPERTIES COMPILE_OPTIONS "-w")
  set_target_properties(vertebra_service PROPERTIES EXPORT_NAME vertebra_service)

  add_executable(vertebra-echo-server tools/service/vertebra-echo-server.cpp)
  target_link_libraries(vertebra-echo-server PRIVATE vertebra_service CLI11::CLI11 vertebra_warnings)
  install(TARGETS vertebra-echo-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  # The planner server and client (tools/service/, not tools/vertebra-*.cpp:
  # those are core tools that do not link the service library).
  foreach(tool vertebra-server vertebra-client)
    add_executable(${tool} tools/service/${tool}.cpp)
    target_link_libraries(${tool} PRIVATE vertebra_service vertebra CLI11::CLI11 yaml-cpp nlohmann_json::nlohmann_json
      vertebra_warnings)
    install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endforeach()
endif()

# ---------------------------------------------------------------------- viewer
# vertebra_view: the HTML viewer generator (tools/view/view_html.*), used by
# vertebra-view, vertebra-solve --view and vertebra-client plan --view. Its
# JavaScript, CSS and HTML template are real files in tools/view/, read at
# generation time from the source tree or the installed share/vertebra/view.
set(VERTEBRA_SOURCE_VIEW_DIR "${CMAKE_CURRENT_SOURCE_DIR}/tools/view")
set(VERTEBRA_INSTALL_VIEW_DIR "${CMAKE_INSTALL_FULL_DATADIR}/vertebra/view")
add_library(vertebra_view STATIC tools/view/view_html.cpp tools/view/view_data.cpp
  tools/view/view_robot.cpp tools/view/view_plots.cpp)
target_include_directories(vertebra_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools
  PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(vertebra_view PUBLIC vertebra nlohmann_json::nlohmann_json
  PRIVATE ${urdfdom_LIBRARIES})
target_compile_definitions(vertebra_view PRIVATE
  VERTEBRA_SOURCE_VIEW_DIR="${VERTEBRA_SOURCE_VIEW_DIR}"
  VERTEBRA_INSTALL_VIEW_DIR="${VERTEBRA_INSTALL_VIEW_DIR}")
target_link_libraries(vertebra_view PRIVATE vertebra_warnings)
file(GLOB VERTEBRA_VIEW_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/view/viewer-*.js)
install(FILES ${VERTEBRA_VIEW_SCRIPTS} tools/view/viewer.css tools/view/template.html
  tools/view/vertebra-view-browser.py DESTINATION ${CMAKE_INSTALL_DATADIR}/vertebra/view)

# ---------------------------------------------------------------------- tools
function(vertebra_tool name)
  add_executable(${name} tools/${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE vertebra CLI11::CLI11 nlohmann_json::nlohmann_json vertebra_warnings)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
file(GLOB VERTEBRA_TOOL_SOURCES CONFIGURE_DEPENDS tools/vertebra-*.cpp)
foreach(src ${VERTEBRA_TOOL_SOURCES})
  get_filename_component(tool ${src} NAME_WE)
  if(NOT tool STREQUAL "vertebra-bench")
    vertebra_tool(${tool})
  endif()
endforeach()
target_link_libraries(vertebra-view PRIVATE vertebra_view)
target_link_libraries(vertebra-solve PRIVATE vertebra_view)
# vertebra-mpc's loop (tools/mpc/, shared with vertebra-bench --replan); with the
# service layer also --server (tools/mpc/remote_replanner.cpp).
target_sources(vertebra-mpc PRIVATE tools/mpc/mpc_loop.cpp)
target_include_directories(vertebra-mpc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools)
if(VERTEBRA_HAVE_SERVICE)
  target_sources(vertebra-mpc PRIVATE tools/mpc/remote_replanner.cpp)
  target_link_libraries(vertebra-mpc PRIVATE vertebra_service)
  target_compile_definitions(vertebra-mpc PRIVATE VERTEBRA_MPC_WITH_SERVICE=1)
endif()
if(TARGET vertebra-client)
  target_link_libraries(vertebra-client PRIVATE vertebra_view)
endif()

if(VERTEBRA_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/vertebra-bench.cpp)
  find_package(benchmark REQUIRED)
  file(GLOB VERTEBRA_BENCH_SOURCES CONFIGURE_DEPENDS tools/bench/*.cpp)
  # tools/bench/sweep_remote.cpp (--sweep --servers N: the grid over DDS) is
  # the one source that needs the service library.
  if(NOT VERTEBRA_HAVE_SERVICE)
    list(REMOVE_ITEM VERTEBRA_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench/sweep_remote.cpp)
  endif()
  list(APPEND VERTEBRA_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tools/mpc/mpc_loop.cpp)
  if(VERTEBRA_HAVE_SERVICE)
    list(APPEND VERTEBRA_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tools/mpc/remote_replanner.cpp)
  endif()
  add_executable(vertebra-bench tools/vertebra-bench.cpp ${VERTEBRA_BENCH_SOURCES})
  target_link_libraries(vertebra-bench PRIVATE vertebra benchmark::benchmark
    CLI11::CLI11 nlohmann_json::nlohmann_json vertebra_warnings)
  target_include_directories(vertebra-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools)
  if(VERTEBRA_HAVE_SERVICE)
    target_link_libraries(vertebra-bench PRIVATE vertebra_service)
    target_compile_definitions(vertebra-bench PRIVATE VERTEBRA_BENCH_WITH_SERVICE=1)
  endif()
  install(TARGETS vertebra-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---------------------------------------------------------------------- tests
if(VERTEBRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

if(VERTEBRA_BUILD_FUZZERS)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_subdirectory(test/fuzz)
  else()
    message(WARNING "VERTEBRA_BUILD_FUZZERS needs clang (CMAKE_CXX_COMPILER=clang++); fuzzers not built")
  endif()
endif()

# -------------------------------------------------------------------- install
install(TARGETS vertebra EXPORT vertebraTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(VERTEBRA_HAVE_SERVICE)
  install(TARGETS vertebra_service EXPORT vertebraTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  foreach(package vertebra_msgs builtin_interfaces unique_identifier_msgs action_msgs)
    install(DIRECTORY ${VERTEBRA_GENERATED_DIR}/interfaces/${package}
      DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  endforeach()
endif()
install(DIRECTORY include/vertebra DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h" PATTERN "*.md")
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vertebra/config)
install(EXPORT vertebraTargets NAMESPACE vertebra::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vertebra)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/vertebraConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vertebraConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vertebra)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vertebraConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vertebraConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/vertebraConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vertebra)
