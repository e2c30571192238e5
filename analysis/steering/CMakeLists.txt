# Steering authority (how fast constant PMTG outputs turn the robot, each
# way): the library behind bench/steering_probe and its test.
add_library(hrlq_steering STATIC steering_authority.cc)
target_include_directories(hrlq_steering PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
target_link_libraries(hrlq_steering PUBLIC hrlq)

add_executable(hrlq_steering_tests steering_authority_test.cc)
target_link_libraries(hrlq_steering_tests PRIVATE hrlq_steering GTest::gtest_main)
gtest_discover_tests(hrlq_steering_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
