# The engine's layers: one target per folder of src/, its files listed, its
# dependencies declared. hrlq_layer() records the graph; check_layers.cmake and
# check_layer_links.sh hold the code to it (see the top-level CMakeLists.txt).

set(HRLQ_LAYER_NAMES core sim io task control learn study cli)
set_property(GLOBAL PROPERTY HRLQ_LAYERS "")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/layers)

# hrlq_layer(<name> [DEPENDS <layer>...] SOURCES <file>... [OPTIONAL_SOURCES <file>...]
#            [PUBLIC_LIBS ...] [PRIVATE_LIBS ...] [KIND EXECUTABLE TARGET <target>])
# Files are relative to src/<name>/. OPTIONAL_SOURCES belong to the layer (and
# are checked) but are compiled only where the caller adds them (MPI glue).
function(hrlq_layer name)
  cmake_parse_arguments(L "" "KIND;TARGET" "DEPENDS;SOURCES;OPTIONAL_SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  if(NOT L_TARGET)
    set(L_TARGET hrlq_${name})
  endif()
  set(files "")
  foreach(f ${L_SOURCES})
    list(APPEND files ${CMAKE_SOURCE_DIR}/src/${name}/${f})
  endforeach()
  set(all_files ${files})
  foreach(f ${L_OPTIONAL_SOURCES})
    list(APPEND all_files ${CMAKE_SOURCE_DIR}/src/${name}/${f})
  endforeach()

  # What this layer may include: itself and, transitively, what it declares.
  set(allowed ${name})
  foreach(dep ${L_DEPENDS})
    get_property(dep_allowed GLOBAL PROPERTY HRLQ_LAYER_ALLOWED_${dep})
    if(NOT dep_allowed)
      message(FATAL_ERROR "layer ${name}: depends on ${dep}, which is not declared before it")
    endif()
    list(APPEND allowed ${dep_allowed})
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  set_property(GLOBAL PROPERTY HRLQ_LAYER_ALLOWED_${name} "${allowed}")
  set_property(GLOBAL PROPERTY HRLQ_LAYER_DEPENDS_${name} "${L_DEPENDS}")
  set_property(GLOBAL PROPERTY HRLQ_LAYER_FILES_${name} "${all_files}")
  set_property(GLOBAL PROPERTY HRLQ_LAYER_TARGET_${name} "${L_TARGET}")
  set_property(GLOBAL APPEND PROPERTY HRLQ_LAYERS ${name})

  if(L_KIND STREQUAL "EXECUTABLE")
    add_executable(${L_TARGET} ${files})
    set(scope PRIVATE)
  else()
    add_library(${L_TARGET} STATIC ${files})
    target_include_directories(${L_TARGET} PUBLIC ${CMAKE_SOURCE_DIR}/src)
    set(scope PUBLIC)
  endif()
  foreach(dep ${L_DEPENDS})
    target_link_libraries(${L_TARGET} ${scope} hrlq_${dep})
  endforeach()
  if(L_PUBLIC_LIBS)
    target_link_libraries(${L_TARGET} ${scope} ${L_PUBLIC_LIBS})
  endif()
  if(L_PRIVATE_LIBS)
    target_link_libraries(${L_TARGET} PRIVATE ${L_PRIVATE_LIBS})
  endif()

  # A back edge (an include of a layer not declared) fails the build.
  string(REPLACE ";" "," allowed_arg "${allowed}")
  string(REPLACE ";" "," files_arg "${all_files}")
  set(stamp ${CMAKE_BINARY_DIR}/layers/${name}.includes.stamp)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DMODE=includes -DLAYER=${name} -DALLOWED=${allowed_arg}
            -DFILES=${files_arg} -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${all_files} ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake
    COMMENT "Checking the includes of layer ${name}" VERBATIM)
  add_custom_target(${L_TARGET}_includes DEPENDS ${stamp})
  add_dependencies(${L_TARGET} ${L_TARGET}_includes)
endfunction()

# The ctest checks of the whole graph: every file of src/ belongs to its
# folder's layer, and the built archives need no symbol of an undeclared layer.
function(hrlq_layer_tests)
  get_property(layers GLOBAL PROPERTY HRLQ_LAYERS)
  set(listing "")
  set(link_args "")
  foreach(name ${layers})
    get_property(files GLOBAL PROPERTY HRLQ_LAYER_FILES_${name})
    string(REPLACE ";" "," files_arg "${files}")
    list(APPEND listing "${name}=${files_arg}")
    get_property(target GLOBAL PROPERTY HRLQ_LAYER_TARGET_${name})
    get_target_property(kind ${target} TYPE)
    if(kind STREQUAL "STATIC_LIBRARY")
      get_property(deps GLOBAL PROPERTY HRLQ_LAYER_ALLOWED_${name})
      list(REMOVE_ITEM deps ${name})
      string(REPLACE ";" "," deps_arg "${deps}")
      list(APPEND link_args "${name}:$<TARGET_FILE:${target}>:${deps_arg}")
    endif()
  endforeach()
  string(REPLACE ";" "|" listing_arg "${listing}")
  add_test(NAME layers_files_listed
    COMMAND ${CMAKE_COMMAND} -DMODE=listed -DSRC=${CMAKE_SOURCE_DIR}/src
            "-DLISTING=${listing_arg}" -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake)
  add_test(NAME layers_link_separately
    COMMAND bash ${CMAKE_SOURCE_DIR}/cmake/check_layer_links.sh ${CMAKE_NM} ${link_args})
endfunction()
