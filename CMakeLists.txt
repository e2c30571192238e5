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
add_compile_options(-Wall -Wextra -Wshadow -ffp-contract=off)
# CI builds with warnings as errors (.ci/run); off by default so a newer
# compiler's new warning does not stop a user's build.
option(HRLQ_WERROR "Treat compiler warnings as errors" OFF)
if(HRLQ_WERROR)
  add_compile_options(-Werror)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

# libFuzzer targets of the parsers (tests/fuzz/; `make fuzz`): clang only.
# Every file is built with coverage instrumentation and ASan + UBSan, so the
# fuzz build goes in a folder of its own (build-fuzz/).
option(HRLQ_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(HRLQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HRLQ_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

option(HRLQ_WITH_MPI "Build MPI support (Open MPI) for multi-machine training" ON)
option(HRLQ_WITH_ANALYSIS "Build the analysis tools (OpenCV, OSMesa, Ceres)" ON)
# The Python module (python/, pybind11) links the engine's static libraries
# into a shared object, so they are compiled position-independent.
option(HRLQ_WITH_PYTHON "Build the Python module hrlq (pybind11, Debian's /usr/bin/python3)" ON)
if(HRLQ_WITH_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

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
# The engine: one static library per layer (each folder of src/), with its
# sources listed and its dependencies declared. The declared graph is the
# design (src/../shared GUIDE): core <- sim <- io <- task <- control <- learn
# <- study <- cli. cmake/check_layers.cmake holds every layer to it: at build time a
# layer's files may include only its own and its declared layers' headers
# (a back edge fails the build), and the `layers` test checks every file of
# src/ belongs to its folder's target and, on the built archives, that no
# layer needs a symbol only a layer it does not declare defines.
# ---------------------------------------------------------------------------
include(cmake/layers.cmake)

hrlq_layer(core
  SOURCES atomic_file.cc atomic_file.h checks.cc checks.h csv.cc csv.h error.cc error.h folder_lock.cc folder_lock.h
          limits.h staged_folder.cc staged_folder.h
          obs_normalisation.h progress_line.h random.h running_stats.h seed_tags.h
  PUBLIC_LIBS Eigen3::Eigen fmt::fmt spdlog::spdlog)
target_include_directories(hrlq_core PUBLIC ${CMAKE_BINARY_DIR}/generated)
add_dependencies(hrlq_core hrlq_version)
target_compile_definitions(hrlq_core PUBLIC SPDLOG_FMT_EXTERNAL)

# Bullet, urdfdom and tinyxml2 are private to sim: no header of src/ names them.
hrlq_layer(sim DEPENDS core
  SOURCES leg_model.cc leg_model.h minitaur_sim.cc minitaur_sim.h
          motor_commands.cc motor_commands.h motor_model.cc motor_model.h
          open_loop_gait.cc open_loop_gait.h robot_description.cc robot_description.h
          robot_model.cc robot_model.h sim_options.cc sim_options.h world.cc world.h
  PRIVATE_LIBS PkgConfig::BULLETF64 urdfdom::urdfdom_model tinyxml2::tinyxml2)
target_sources(hrlq_sim PRIVATE ${CMAKE_BINARY_DIR}/generated/embedded_urdf.cc)

# The file readers shared by the layers above (strict YAML and JSON fields,
# the simulation config).
hrlq_layer(io DEPENDS core sim
  SOURCES json_fields.h sim_config.cc sim_config.h yaml_fields.cc yaml_fields.h yaml_tree.cc yaml_tree.h
  PUBLIC_LIBS yaml-cpp nlohmann_json::nlohmann_json)

hrlq_layer(task DEPENDS core io
  SOURCES path.cc path.h path_design.cc path_design.h path_io.cc path_io.h path_task.cc path_task.h taut_curve.cc taut_curve.h
          turn_demand.cc turn_demand.h)

hrlq_layer(control DEPENDS core sim io task
  SOURCES evaluation.cc evaluation.h expert_reward.cc expert_reward.h hierarchical_policy.cc hierarchical_policy.h
          linear_policy.cc linear_policy.h path_episode.cc path_episode.h pmtg.cc pmtg.h policy_io.cc policy_io.h
          rollout.cc rollout.h
  PUBLIC_LIBS nlohmann_json::nlohmann_json)

# learn: the numeric core of training (ARS, the trainer, executors,
# problems) and one run (its spec, folder and training).
hrlq_layer(learn DEPENDS core sim io task control
  SOURCES ars.cc ars.h ars_checkpoint.cc ars_checkpoint.h
          executor.cc executor.h
          learning_curve.cc learning_curve.h locomotion_problem.cc locomotion_problem.h
          problem.h run_folder.cc run_folder.h run_spec.cc run_spec.h
          trainer.cc trainer.h training_config.cc training_config.h training_run.cc training_run.h
          unicycle_problem.cc unicycle_problem.h
  OPTIONAL_SOURCES executor_mpi.cc
  PUBLIC_LIBS OpenMP::OpenMP_CXX)

# MPI glue is optional: without MPI the executor runs on one machine.
if(HRLQ_WITH_MPI)
  target_sources(hrlq_learn PRIVATE src/learn/executor_mpi.cc)
  # Private: no header of src/ includes <mpi.h> (the handles are in executor_mpi.cc).
  target_link_libraries(hrlq_learn PRIVATE MPI::MPI_CXX)
  target_compile_definitions(hrlq_learn PUBLIC HRLQ_HAVE_MPI=1)
endif()

# study: many runs as one experiment (experiment files, the stage graph, the
# batch, selection, aggregation), above the runs it orchestrates.
hrlq_layer(study DEPENDS core sim io task control learn
  SOURCES aggregate.cc aggregate.h batch.cc batch.h experiment.cc experiment.h
          experiment_check.cc experiment_check.h selection.cc selection.h stage_graph.cc stage_graph.h)

# The umbrella: every engine layer, for the tests, benchmarks and analysis.
add_library(hrlq INTERFACE)
target_link_libraries(hrlq INTERFACE hrlq_core hrlq_sim hrlq_io hrlq_task hrlq_control hrlq_learn hrlq_study)

hrlq_layer(cli DEPENDS core sim io task control learn study KIND EXECUTABLE TARGET hrl
  SOURCES cmd_batch.cc cmd_eval.cc cmd_path.cc cmd_policy.cc cmd_sim.cc cmd_train.cc
          commands.cc commands.h flag_checks.h main.cc
  PRIVATE_LIBS CLI11::CLI11)

# ---------------------------------------------------------------------------
# Tests: one GoogleTest binary, each test registered with ctest.
# ---------------------------------------------------------------------------
enable_testing()
include(GoogleTest)

# Test-only code (problems with known optima for ARS) stays out of the engine.
add_library(hrlq_test_support STATIC tests/test_problems.cc tests/test_problems.h)
target_include_directories(hrlq_test_support PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(hrlq_test_support PUBLIC hrlq)

file(GLOB HRLQ_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cc)
list(FILTER HRLQ_TEST_SOURCES EXCLUDE REGEX ".*_mpi_test\\.cc$")
add_executable(hrlq_tests ${HRLQ_TEST_SOURCES} tests/test_main.cc)
target_link_libraries(hrlq_tests PRIVATE hrlq hrlq_test_support GTest::gtest GTest::gmock)
target_compile_definitions(hrlq_tests PRIVATE
  HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HRLQ_HRL_BINARY="$<TARGET_FILE:hrl>")
add_dependencies(hrlq_tests hrl)
gtest_discover_tests(hrlq_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)

file(GLOB HRLQ_MPI_TEST_SOURCES CONFIGURE_DEPENDS tests/*_mpi_test.cc)
if(HRLQ_WITH_MPI AND HRLQ_MPI_TEST_SOURCES)
  foreach(src ${HRLQ_MPI_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE hrlq hrlq_test_support GTest::gtest MPI::MPI_CXX)
    target_compile_definitions(${name} PRIVATE HRLQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_test(NAME ${name}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe
                     --allow-run-as-root $<TARGET_FILE:${name}>)
    # Under make sanitize: ASan's slow unwinder, so that leaks inside OpenMPI
    # (no frame pointers) have whole stacks and its LSan suppressions
    # (tests/sanitizers/lsan.supp) match; no effect on other builds.
    set_tests_properties(${name} PROPERTIES TIMEOUT 600
                         ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
  endforeach()
endif()

# The layer checks, and proof that they catch a back edge: an include of an
# undeclared layer, and a symbol needed from one (two tiny fixture archives).
hrlq_layer_tests()

# The README's "Your first study" walkthrough (its own code blocks, in order)
# and every examples/ config, at a tiny budget from a clean folder, so that
# the docs cannot drift from the program (tests/docs/walkthrough_test.py).
foreach(mode readme examples)
  add_test(NAME docs_${mode} COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/docs/walkthrough_test.py ${mode}
                                     ${CMAKE_SOURCE_DIR} $<TARGET_FILE:hrl>)
  set_tests_properties(docs_${mode} PROPERTIES TIMEOUT 300)
endforeach()
add_test(NAME layers_catch_include_back_edge
  COMMAND ${CMAKE_COMMAND} -DMODE=includes -DLAYER=control -DALLOWED=control,core,sim,io,task
          -DFILES=${CMAKE_SOURCE_DIR}/tests/layers/back_edge_include.h
          -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layers_catch_include_back_edge PROPERTIES
  PASS_REGULAR_EXPRESSION "back_edge_include.h:[0-9]+: layer control may not include learn/")
# learn (one run) may not reach up into study (an experiment of runs).
add_test(NAME layers_catch_study_back_edge
  COMMAND ${CMAKE_COMMAND} -DMODE=includes -DLAYER=learn -DALLOWED=learn,core,sim,io,task,control
          -DFILES=${CMAKE_SOURCE_DIR}/tests/layers/back_edge_study.h
          -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layers_catch_study_back_edge PROPERTIES
  PASS_REGULAR_EXPRESSION "back_edge_study.h:[0-9]+: layer learn may not include study/")
add_library(hrlq_layer_fixture_low STATIC tests/layers/low.cc)
add_library(hrlq_layer_fixture_high STATIC tests/layers/high.cc)
add_test(NAME layers_catch_link_back_edge
  COMMAND bash ${CMAKE_SOURCE_DIR}/cmake/check_layer_links.sh ${CMAKE_NM}
          low:$<TARGET_FILE:hrlq_layer_fixture_low>:
          high:$<TARGET_FILE:hrlq_layer_fixture_high>:low)
set_tests_properties(layers_catch_link_back_edge PROPERTIES
  PASS_REGULAR_EXPRESSION "back edge: layer low needs 1 symbol\\(s\\) of layer high")

# ---------------------------------------------------------------------------
# Benchmarks (never run by ctest) and the fidelity study: not part of the
# default build (tests do not need them; `make bench` builds them all, or
# `cmake --build build --target <name>` one).
# ---------------------------------------------------------------------------
add_custom_target(hrlq_benchmarks)
file(GLOB HRLQ_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cc)
foreach(src ${HRLQ_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  add_dependencies(hrlq_benchmarks ${name})
  target_link_libraries(${name} PRIVATE hrlq benchmark::benchmark CLI11::CLI11 PkgConfig::BULLETF64)
  if(HRLQ_WITH_MPI)  # bench_train re-launches itself under mpirun
    target_compile_definitions(${name} PRIVATE HRLQ_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endforeach()

# ---------------------------------------------------------------------------
# Analysis tools: read what the engine writes.
# ---------------------------------------------------------------------------
if(HRLQ_WITH_ANALYSIS AND EXISTS ${CMAKE_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
  # The steering probe measures steering authority (analysis/steering).
  target_link_libraries(steering_probe PRIVATE hrlq_steering)
endif()

# ---------------------------------------------------------------------------
# The Python module: build/python/hrlq (README.md, "Python").
# ---------------------------------------------------------------------------
if(HRLQ_WITH_PYTHON)
  add_subdirectory(python)
endif()

# ---------------------------------------------------------------------------
# Fuzz targets of the parsers, and the ctest of their committed inputs (after
# analysis/: the log parsers are fuzzed too).
# ---------------------------------------------------------------------------
add_subdirectory(tests/fuzz)

# ---------------------------------------------------------------------------
# Test binaries compile at -O0: their own code is not the hot path (the
# engine's libraries they call stay -O2), and a clean build, which CI does,
# spends about half its time on tests. The big one also gets a precompiled
# header of the heavy library headers (GoogleTest, Eigen, yaml-cpp,
# nlohmann/json, spdlog): together about 1.8x faster per test file (20.7 s
# against 31.4 s, 12.1 against 22.7 on two files). The small test binaries
# would need a header of their own each (GCC refuses one built under other
# -D definitions), which costs more than it saves for 2-6 files.
# ---------------------------------------------------------------------------
target_precompile_headers(hrlq_tests PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <nlohmann/json.hpp>
                          <yaml-cpp/yaml.h> <spdlog/spdlog.h> <filesystem> <fstream> <sstream> <string> <vector>
                          <cmath>)
foreach(t hrlq_tests hrlq_fuzz_regression_tests hrlq_plot_tests hrlq_figures_tests hrlq_latent_tests
          hrlq_compare_tests hrlq_render_tests hrlq_logs_tests hrlq_replay_tests ars_mpi_test training_mpi_test)
  if(TARGET ${t})
    target_compile_options(${t} PRIVATE -O0)
  endif()
endforeach()
