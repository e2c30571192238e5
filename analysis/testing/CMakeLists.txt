# Test helpers shared by the analysis areas' tests: reading rendered images
# back to check pixels (what must be where), never hashes.
add_library(hrlq_analysis_testing STATIC image_probe.cc temp_dir.cc)
target_include_directories(hrlq_analysis_testing PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
target_link_libraries(hrlq_analysis_testing PUBLIC hrlq_plot PRIVATE opencv_core opencv_imgcodecs)
