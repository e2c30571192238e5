# The latent-space sweep (claim 3): the low level under fixed latent commands,
# its summary numbers over a stage's seeds, the arrow-field and track figures;
# `hrl latent sweep`.
add_library(hrlq_latent STATIC latent_sweep.cc stage_sweep.cc sweep_figures.cc)
target_include_directories(hrlq_latent PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
target_link_libraries(hrlq_latent PUBLIC hrlq hrlq_plot)

target_sources(hrl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_latent.cc)
target_link_libraries(hrl PRIVATE hrlq_latent hrlq_figures)

add_executable(hrlq_latent_tests latent_sweep_test.cc sweep_figures_test.cc cmd_latent_test.cc)
target_link_libraries(hrlq_latent_tests PRIVATE hrlq_latent hrlq_analysis_testing GTest::gtest_main)
target_compile_definitions(hrlq_latent_tests PRIVATE
  HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HRLQ_HRL_BINARY="$<TARGET_FILE:hrl>")
add_dependencies(hrlq_latent_tests hrl)
gtest_discover_tests(hrlq_latent_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
