# The plotting layer: figures as data (panels of lines, bands, polygons,
# markers, arrows, text), drawn by PLplot's cairo driver into PNG, PDF or SVG.
add_library(hrlq_plot STATIC color.cc figure.cc)
target_include_directories(hrlq_plot PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
target_link_libraries(hrlq_plot PUBLIC hrlq PRIVATE PkgConfig::PLPLOT)

add_executable(hrlq_plot_tests color_test.cc figure_test.cc)
target_link_libraries(hrlq_plot_tests PRIVATE hrlq_plot hrlq_analysis_testing GTest::gtest_main)
gtest_discover_tests(hrlq_plot_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
