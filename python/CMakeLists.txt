# The Python module `hrlq`: the compiled part (_hrlq, pybind11) beside the
# package's Python files in build/python/hrlq, importable with
# PYTHONPATH=build/python. Debian's interpreter, found by its path: a user's
# PATH may put another Python first, without numpy or pytest.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for (Debian's)")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
message(STATUS "Python module hrlq for ${Python3_EXECUTABLE} (${Python3_VERSION}): PYTHONPATH=${CMAKE_BINARY_DIR}/python")

set(HRLQ_PY_DIR ${CMAKE_BINARY_DIR}/python/hrlq)
# NO_EXTRAS: no link-time optimisation (its serial-LTRANS warning on every
# link) and no stripping; the engine it links is already -O2.
pybind11_add_module(_hrlq NO_EXTRAS hrlq_module.cc)
target_link_libraries(_hrlq PRIVATE hrlq OpenMP::OpenMP_CXX)
set_target_properties(_hrlq PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HRLQ_PY_DIR})
# The package's Python files beside it, copied whenever they change (a
# change to them alone must reach build/python too).
add_custom_command(OUTPUT ${HRLQ_PY_DIR}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/hrlq/__init__.py ${HRLQ_PY_DIR}/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hrlq/__init__.py VERBATIM)
add_custom_target(hrlq_python_files ALL DEPENDS ${HRLQ_PY_DIR}/__init__.py)
add_dependencies(_hrlq hrlq_python_files)
add_dependencies(_hrlq hrl)

# The module's pytest suite, as a ctest entry (make test, CI).
add_test(NAME python_pytest
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python HRLQ_SOURCE_DIR=${CMAKE_SOURCE_DIR}
          HRLQ_HRL=$<TARGET_FILE:hrl> ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_pytest PROPERTIES TIMEOUT 600)
