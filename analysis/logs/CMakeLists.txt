# analysis/logs: the robot's protobuf log, motion-capture CSVs and marker
# layouts (readers, writers, `hrl log show|convert`, `hrl eval --log-proto`).
add_library(hrlq_log_proto STATIC)
protobuf_generate(TARGET hrlq_log_proto LANGUAGE cpp
                  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/robotics_messages.proto
                         ${CMAKE_CURRENT_SOURCE_DIR}/minitaur_log.proto
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(hrlq_log_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hrlq_log_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to warn about.
target_compile_options(hrlq_log_proto PRIVATE -w)

add_library(hrlq_logs STATIC robot_log.cc mocap.cc c3d.cc log_kind.cc)
target_include_directories(hrlq_logs PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
target_link_libraries(hrlq_logs PUBLIC hrlq PRIVATE hrlq_log_proto)

target_sources(hrl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_log.cc)
target_link_libraries(hrl PRIVATE hrlq_logs)

add_executable(hrlq_logs_tests robot_log_test.cc mocap_test.cc c3d_test.cc ${CMAKE_SOURCE_DIR}/tests/test_main.cc)
target_include_directories(hrlq_logs_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(hrlq_logs_tests PRIVATE hrlq_logs hrlq_log_proto GTest::gtest)
target_compile_definitions(hrlq_logs_tests PRIVATE
  HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HRLQ_HRL_BINARY="$<TARGET_FILE:hrl>")
add_dependencies(hrlq_logs_tests hrl)
gtest_discover_tests(hrlq_logs_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
