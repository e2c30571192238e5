# Figures of rollouts and training: the top-down path figure, the high-level
# timeline, learning curves, the expert's steering figure; the `hrl figure`
# subcommand.
add_library(hrlq_figures STATIC path_figure.cc figure_inputs.cc learning_curves.cc run_curves.cc timeline.cc expert_figure.cc
            repertoire_figure.cc)
target_include_directories(hrlq_figures PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
target_link_libraries(hrlq_figures PUBLIC hrlq hrlq_plot)

target_sources(hrl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_figure.cc)
target_link_libraries(hrl PRIVATE hrlq_figures)

add_executable(hrlq_figures_tests path_figure_test.cc learning_curves_test.cc timeline_test.cc expert_figure_test.cc cmd_figure_test.cc
  repertoire_figure_test.cc)
target_link_libraries(hrlq_figures_tests PRIVATE hrlq_figures hrlq_analysis_testing GTest::gtest_main)
target_compile_definitions(hrlq_figures_tests PRIVATE
  HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HRLQ_HRL_BINARY="$<TARGET_FILE:hrl>")
add_dependencies(hrlq_figures_tests hrl)
gtest_discover_tests(hrlq_figures_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
