# Two experiments' aggregates compared: what moved beyond its standard error,
# per learning curve and summary row, and the claims that no longer hold;
# the `hrl compare` subcommand (make compare).
add_library(hrlq_compare STATIC compare.cc)
target_include_directories(hrlq_compare PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
target_link_libraries(hrlq_compare PUBLIC hrlq hrlq_figures)

target_sources(hrl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_compare.cc)
target_link_libraries(hrl PRIVATE hrlq_compare)

add_executable(hrlq_compare_tests compare_test.cc)
target_link_libraries(hrlq_compare_tests PRIVATE hrlq_compare hrlq_analysis_testing GTest::gtest_main)
target_compile_definitions(hrlq_compare_tests PRIVATE HRLQ_HRL_BINARY="$<TARGET_FILE:hrl>")
add_dependencies(hrlq_compare_tests hrl)
gtest_discover_tests(hrlq_compare_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
