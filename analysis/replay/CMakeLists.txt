# analysis/replay: marker pose solving, clock and frame alignment (Ceres),
# the hardware emulator, replay through the high level, segments, metrics.
add_library(hrlq_replay STATIC marker_pose.cc pose_track.cc align.cc emulator.cc replay.cc replay_figures.cc sysid.cc solve.cc solve.h)
target_include_directories(hrlq_replay PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
target_link_libraries(hrlq_replay PUBLIC hrlq hrlq_logs hrlq_plot hrlq_figures PRIVATE Ceres::ceres)

target_sources(hrl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_emulate.cc ${CMAKE_CURRENT_SOURCE_DIR}/cmd_replay.cc
                           ${CMAKE_CURRENT_SOURCE_DIR}/cmd_sysid.cc)
target_link_libraries(hrl PRIVATE hrlq_replay)

add_executable(hrlq_replay_tests marker_pose_test.cc align_test.cc replay_test.cc replay_figures_test.cc samples_test.cc solve_test.cc sysid_test.cc ${CMAKE_SOURCE_DIR}/tests/test_main.cc)
target_include_directories(hrlq_replay_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(hrlq_replay_tests PRIVATE hrlq_replay hrlq_analysis_testing GTest::gtest)
target_compile_definitions(hrlq_replay_tests PRIVATE
  HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HRLQ_HRL_BINARY="$<TARGET_FILE:hrl>")
add_dependencies(hrlq_replay_tests hrl)
gtest_discover_tests(hrlq_replay_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# Benchmark (never run by ctest): marker pose frames/s, 60 s replay time.
add_executable(bench_replay EXCLUDE_FROM_ALL bench_replay.cc)
target_link_libraries(bench_replay PRIVATE hrlq_replay CLI11::CLI11 OpenMP::OpenMP_CXX)
add_dependencies(hrlq_benchmarks bench_replay)
