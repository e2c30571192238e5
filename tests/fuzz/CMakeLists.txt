# Fuzz targets of the parsers of user input (tests/README.md).
#
# Always: the targets' bodies as a library, and the ctest that runs the
# committed regression inputs and seed corpora through them (no clang needed).
# With -DHRLQ_FUZZ=ON (clang; `make fuzz` configures build-fuzz/): one
# libFuzzer executable per target, fuzz_<name>, all built by `hrlq_fuzz`.
set(HRLQ_FUZZ_SOURCES fuzz_targets.h engine_targets.cc)
set(HRLQ_FUZZ_ENGINE_TARGETS path experiment training_config sim_config policy motor_commands trajectory)
set(HRLQ_FUZZ_LOG_TARGETS robot_log mocap c3d marker_layout)
if(TARGET hrlq_logs)
  list(APPEND HRLQ_FUZZ_SOURCES log_targets.cc)
  set(HRLQ_FUZZ_ALL_TARGETS ${HRLQ_FUZZ_ENGINE_TARGETS} ${HRLQ_FUZZ_LOG_TARGETS})
else()
  list(APPEND HRLQ_FUZZ_SOURCES no_log_targets.cc)
  set(HRLQ_FUZZ_ALL_TARGETS ${HRLQ_FUZZ_ENGINE_TARGETS})
endif()
add_library(hrlq_fuzz_targets STATIC ${HRLQ_FUZZ_SOURCES})
target_include_directories(hrlq_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hrlq_fuzz_targets PUBLIC hrlq)
target_compile_definitions(hrlq_fuzz_targets PRIVATE HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(TARGET hrlq_logs)
  target_link_libraries(hrlq_fuzz_targets PUBLIC hrlq_logs)
endif()

add_executable(hrlq_fuzz_regression_tests fuzz_regression_test.cc ${CMAKE_SOURCE_DIR}/tests/test_main.cc)
target_link_libraries(hrlq_fuzz_regression_tests PRIVATE hrlq_fuzz_targets GTest::gtest)
target_compile_definitions(hrlq_fuzz_regression_tests PRIVATE HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(hrlq_fuzz_regression_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)

if(HRLQ_FUZZ)
  add_custom_target(hrlq_fuzz)
  foreach(name ${HRLQ_FUZZ_ALL_TARGETS})
    add_executable(fuzz_${name} fuzz_main.cc)
    target_link_libraries(fuzz_${name} PRIVATE hrlq_fuzz_targets)
    target_compile_definitions(fuzz_${name} PRIVATE HRLQ_FUZZ_TARGET="${name}"
                               HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(hrlq_fuzz fuzz_${name})
  endforeach()
endif()
