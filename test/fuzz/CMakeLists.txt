# libFuzzer harnesses (issue 15): built only with clang and
# -DVERTEBRA_BUILD_FUZZERS=ON; the library must then be compiled with
# -fsanitize=fuzzer-no-link (and usually address,undefined) for coverage, which
# tools/fuzz-and-sanitize.sh does. Each target runs as a libFuzzer binary:
#   build-asan/test/fuzz/fuzz_problem -max_total_time=60 corpus/ seeds/
foreach(name fuzz_robot fuzz_problem fuzz_plan_json fuzz_trajectory_csv)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE vertebra vertebra_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# The DDS request decoding and validation of vertebra-server (needs the
# service layer: tools/fuzz-and-sanitize.sh builds it without its tests).
if(TARGET vertebra_service)
  add_executable(fuzz_dds_request fuzz_dds_request.cpp)
  target_link_libraries(fuzz_dds_request PRIVATE vertebra_service vertebra vertebra_warnings)
  target_compile_options(fuzz_dds_request PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_dds_request PRIVATE -fsanitize=fuzzer)
endif()
