# The analysis half of the suite: figures, latent sweeps, rendering, log
# replay. It reads what the engine writes through the engine's public headers;
# src/ never depends on anything here. The heavy libraries (OpenCV, OSMesa,
# PLplot, Ceres, protobuf) link privately to the targets below, never to hrlq.
#
# Each area is a sub-folder with its own CMakeLists.txt (its library target,
# its tests). Sub-folders add their `hrl` subcommands with
#   target_sources(hrl PRIVATE cli_file.cc)
# where cli_file.cc registers itself through hrlq::cli::CommandRegistrar
# (src/cli/commands.h); the object is linked into the executable, so the
# registration is never dropped by the linker.

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio freetype)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# find_package(plplot) is broken on Debian 12; pkg-config works.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
find_package(Ceres REQUIRED)
find_package(Protobuf REQUIRED)

# Figures are built from designated initialisers that leave optional fields
# (labels, edges) at their defaults; GCC 12 warns about every one of them.
add_compile_options(-Wno-missing-field-initializers)

file(GLOB HRLQ_ANALYSIS_AREAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(area_cmake ${HRLQ_ANALYSIS_AREAS})
  get_filename_component(area_dir ${area_cmake} DIRECTORY)
  add_subdirectory(${area_dir})
endforeach()
