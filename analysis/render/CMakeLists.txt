# Off-screen 3-D rendering (OSMesa, software GL: no display, no GPU), PNG
# frames and video (OpenCV), `hrl render`, and its benchmark. Only osmesa is
# linked for GL (libGL first would take the GL calls; see DEPENDENCIES.md).
add_library(hrlq_render STATIC scene_renderer.cc frame_output.cc)
target_include_directories(hrlq_render PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
target_link_libraries(hrlq_render PUBLIC hrlq
  PRIVATE PkgConfig::OSMESA opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)

target_sources(hrl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_render.cc)
target_link_libraries(hrl PRIVATE hrlq_render hrlq_figures)

add_executable(hrlq_render_tests scene_renderer_test.cc)
target_link_libraries(hrlq_render_tests PRIVATE hrlq_render hrlq_analysis_testing GTest::gtest_main)
target_compile_definitions(hrlq_render_tests PRIVATE HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(hrlq_render_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# The benchmark lives with the others in bench/ and lands beside them.
add_executable(bench_render EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/bench/render/bench_render.cc)
target_link_libraries(bench_render PRIVATE hrlq_render CLI11::CLI11)
set_target_properties(bench_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_dependencies(hrlq_benchmarks bench_render)
