# Run at build time (cmake -P): writes the version header with the current
# `git describe`, touching it only when the text changes (no rebuild then).
# Inputs: SRC (source dir), OUT (header path), PROJECT_VERSION.
set(HRLQ_GIT_DESCRIBE "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND describe)
    set(HRLQ_GIT_DESCRIBE "${describe}")
  endif()
endif()
configure_file(${SRC}/src/core/version.h.in ${OUT} @ONLY)
