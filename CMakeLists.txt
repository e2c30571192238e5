cmake_minimum_required(VERSION 3.25)
project(hrlq VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Build settings. Release by default: rollouts are the hot path.
# -ffp-contract=off and no -march=native keep floating point identical across
# machines, so MPI runs over several hosts give the same numbers as one.
# ---------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -ffp-contract=off)
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(HRLQ_WITH_MPI "Build MPI support (Open MPI) for multi-machine training" ON)
option(HRLQ_WITH_ANALYSIS "Build the analysis tools (OpenCV, OSMesa, Ceres)" ON)

find_package(PkgConfig REQUIRED)
# Double-precision Bullet: the pkg-config module carries BT_USE_DOUBLE_PRECISION.
# (Prefix BULLETF64, not BULLET: CMake's FindBullet owns that name.)
pkg_check_modules(BULLETF64 REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenMP REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
if(HRLQ_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(WARNING "MPI not found: building without multi-machine support")
    set(HRLQ_WITH_MPI OFF)
  endif()
endif()

# The version header carries `git describe`, refreshed at every build (not
# only when CMake configures), so that run manifests name the code they ran.
set(HRLQ_VERSION_ARGS -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/hrlq/version.h
    -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/src/core/version.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${HRLQ_VERSION_ARGS})
add_custom_target(hrlq_version COMMAND ${CMAKE_COMMAND} ${HRLQ_VERSION_ARGS}
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/hrlq/version.h VERBATIM)

# The robot description is compiled into the library so that `hrl` runs from
# any directory; --robot FILE overrides it.
file(READ ${CMAKE_SOURCE_DIR}/src/sim/minitaur.urdf HRLQ_MINITAUR_URDF)
configure_file(src/sim/embedded_urdf.cc.in ${CMAKE_BINARY_DIR}/generated/embedded_urdf.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS src/sim/minitaur.urdf)

# ---------------------------------------------------------------------------
# The engine: one library, everything but the CLI. Each folder of src/ is one
# layer (core, sim, task, control, learn, io).
# ---------------------------------------------------------------------------
file(GLOB HRLQ_LIB_SOURCES CONFIGURE_DEPENDS
     src/core/*.cc src/sim/*.cc src/task/*.cc src/control/*.cc src/learn/*.cc src/io/*.cc)
list(FILTER HRLQ_LIB_SOURCES EXCLUDE REGEX ".*_mpi\\.cc$")
add_library(hrlq STATIC ${HRLQ_LIB_SOURCES} ${CMAKE_BINARY_DIR}/generated/embedded_urdf.cc)
target_include_directories(hrlq PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
add_dependencies(hrlq hrlq_version)
target_link_libraries(hrlq
  PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json yaml-cpp
         OpenMP::OpenMP_CXX
  PRIVATE PkgConfig::BULLETF64 urdfdom::urdfdom_model tinyxml2::tinyxml2)
target_compile_definitions(hrlq PUBLIC SPDLOG_FMT_EXTERNAL)

# MPI glue lives in its own small library so the engine builds without MPI.
file(GLOB HRLQ_MPI_SOURCES CONFIGURE_DEPENDS src/*/*_mpi.cc)
if(HRLQ_WITH_MPI AND HRLQ_MPI_SOURCES)
  target_sources(hrlq PRIVATE ${HRLQ_MPI_SOURCES})
  target_link_libraries(hrlq PUBLIC MPI::MPI_CXX)
  target_compile_definitions(hrlq PUBLIC HRLQ_HAVE_MPI=1)
endif()

file(GLOB HRLQ_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cc)
add_executable(hrl ${HRLQ_CLI_SOURCES})
target_link_libraries(hrl PRIVATE hrlq CLI11::CLI11)

# ---------------------------------------------------------------------------
# Tests: one GoogleTest binary, each test registered with ctest.
# ---------------------------------------------------------------------------
enable_testing()
include(GoogleTest)
file(GLOB HRLQ_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cc)
list(FILTER HRLQ_TEST_SOURCES EXCLUDE REGEX ".*_mpi_test\\.cc$")
add_executable(hrlq_tests ${HRLQ_TEST_SOURCES} tests/test_main.cc)
target_link_libraries(hrlq_tests PRIVATE hrlq GTest::gtest GTest::gmock)
target_compile_definitions(hrlq_tests PRIVATE
  HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HRLQ_HRL_BINARY="$<TARGET_FILE:hrl>")
add_dependencies(hrlq_tests hrl)
gtest_discover_tests(hrlq_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)

file(GLOB HRLQ_MPI_TEST_SOURCES CONFIGURE_DEPENDS tests/*_mpi_test.cc)
if(HRLQ_WITH_MPI AND HRLQ_MPI_TEST_SOURCES)
  foreach(src ${HRLQ_MPI_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE hrlq GTest::gtest)
    target_compile_definitions(${name} PRIVATE HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_test(NAME ${name}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe
                     --allow-run-as-root $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES TIMEOUT 600)
  endforeach()
endif()

# ---------------------------------------------------------------------------
# Benchmarks (never run by ctest).
# ---------------------------------------------------------------------------
file(GLOB HRLQ_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cc)
foreach(src ${HRLQ_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hrlq benchmark::benchmark CLI11::CLI11 PkgConfig::BULLETF64)
endforeach()

# ---------------------------------------------------------------------------
# Analysis tools: read what the engine writes.
# ---------------------------------------------------------------------------
if(HRLQ_WITH_ANALYSIS AND EXISTS ${CMAKE_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
endif()
