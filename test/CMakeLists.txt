find_package(GTest REQUIRED)
include(GoogleTest)

# Independent readers of URDF for cross-checks (tests only).
# kdl_parser's CMake config drags in ament (ROS 2), so find it by hand.
find_package(orocos_kdl QUIET)
find_library(KDL_PARSER_LIBRARY kdl_parser)
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)

# One gtest binary per layer folder: test/<layer>/*_test.cpp -> vertebra_<layer>_tests.
set(VERTEBRA_TEST_LAYERS common model splines terrain problem solver io ik job service tools)
if(NOT VERTEBRA_HAVE_SERVICE OR NOT VERTEBRA_BUILD_SERVICE_TESTS)
  list(REMOVE_ITEM VERTEBRA_TEST_LAYERS service)
endif()
foreach(layer ${VERTEBRA_TEST_LAYERS})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  # The allocation counter (test/support/allocation_counter.h) interposes malloc.
  # AddressSanitizer (tools/fuzz-and-sanitize.sh) owns malloc, and replacing
  # operator new there makes ASan report new/free mismatches (Eigen and C
  # libraries free what operator new returned): the counting tests are left
  # out of that build; the normal build runs them.
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    list(FILTER layer_sources EXCLUDE REGEX "/no_alloc(ation)?_test\\.cpp$")
  endif()
  if(layer_sources)
    set(target vertebra_${layer}_tests)
    add_executable(${target} ${layer_sources})
    target_link_libraries(${target} PRIVATE vertebra GTest::gtest GTest::gtest_main
      nlohmann_json::nlohmann_json yaml-cpp vertebra_warnings)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${target} PRIVATE
      VERTEBRA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      VERTEBRA_CONFIG_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/config"
      VERTEBRA_BINARY_DIR="${PROJECT_BINARY_DIR}")
    # Test names get the layer as prefix ("ik.LegIkTest.X", "service.PlanServiceTest.X"),
    # so ctest -R selects a layer.
    if(layer STREQUAL "service")
      gtest_discover_tests(${target} TEST_PREFIX "${layer}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
    else()
      gtest_discover_tests(${target} TEST_PREFIX "${layer}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

if(TARGET vertebra_model_tests AND orocos_kdl_FOUND AND KDL_PARSER_LIBRARY AND KDL_PARSER_INCLUDE_DIR)
  target_link_libraries(vertebra_model_tests PRIVATE ${KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES})
  target_include_directories(vertebra_model_tests PRIVATE ${KDL_PARSER_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
  target_compile_definitions(vertebra_model_tests PRIVATE VERTEBRA_HAVE_KDL=1)
endif()
# The full-body inverse dynamics of vertebra-ik against KDL's own Newton-Euler.
if(TARGET vertebra_ik_tests AND orocos_kdl_FOUND AND KDL_PARSER_LIBRARY AND KDL_PARSER_INCLUDE_DIR)
  target_link_libraries(vertebra_ik_tests PRIVATE ${KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES})
  target_include_directories(vertebra_ik_tests PRIVATE ${KDL_PARSER_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
  target_compile_definitions(vertebra_ik_tests PRIVATE VERTEBRA_HAVE_KDL=1)
endif()

# Service tests talk to real Fast DDS participants in other processes
# (vertebra-echo-server, vertebra-server, vertebra-client), on loopback only,
# with a domain id from the PID; vertebra-ik is the reference for whole-plan IK.
if(TARGET vertebra_service_tests)
  target_link_libraries(vertebra_service_tests PRIVATE vertebra_service)
  target_compile_definitions(vertebra_service_tests PRIVATE
    VERTEBRA_ECHO_SERVER_EXE="$<TARGET_FILE:vertebra-echo-server>"
    VERTEBRA_SERVER_EXE="$<TARGET_FILE:vertebra-server>"
    VERTEBRA_CLIENT_EXE="$<TARGET_FILE:vertebra-client>"
    VERTEBRA_IK_EXE="$<TARGET_FILE:vertebra-ik>")
  add_dependencies(vertebra_service_tests vertebra-echo-server vertebra-server vertebra-client vertebra-ik)
endif()

# Command-line tests (exit codes, messages) are shell scripts under test/cli.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${cli_tests})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE_DIR:vertebra-model> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 900)
endforeach()

# Viewer pages in real headless chromium (Debian chromium, driven over the
# DevTools pipe by tools/view/vertebra-view-browser.py; python3 stdlib only).
foreach(case default terrains)
  add_test(NAME view.browser_${case}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/view/browser_test.py ${case}
      $<TARGET_FILE_DIR:vertebra-view> ${PROJECT_SOURCE_DIR})
  set_tests_properties(view.browser_${case} PROPERTIES TIMEOUT 600)
endforeach()

# vertebra-bench --torso-comparison (issue 17): one run of 6 solves (bound 4, 5,
# 6 m, both torso modes, cycle rule fixed) shared by two checks.
if(TARGET vertebra-bench)
  set(torso_out ${CMAKE_CURRENT_BINARY_DIR}/torso_comparison)
  add_test(NAME bench.torso_comparison_run
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/torso_comparison_test.py run
      $<TARGET_FILE_DIR:vertebra-bench> ${torso_out})
  set_tests_properties(bench.torso_comparison_run PROPERTIES TIMEOUT 600 FIXTURES_SETUP torso_comparison)
  foreach(check consistency measures)
    add_test(NAME bench.torso_comparison_${check}
      COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/torso_comparison_test.py ${check} ${torso_out})
    set_tests_properties(bench.torso_comparison_${check} PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED torso_comparison)
  endforeach()
endif()

# Every #include of src/ and include/vertebra/ points one way along the layers
# (README, "Architecture"); the self-test shows a wrong include is caught.
add_test(NAME layering.includes COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.py ${PROJECT_SOURCE_DIR})
add_test(NAME layering.self_test COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.py --self-test)
