# The codec library: no glTF dependency. Sources by pipeline stage (see
# format/src/README.md); encoder-only and decoder-only sources are listed
# apart so that a decoder-only library is possible.
set(SPLINEMESH_FORMAT_COMMON
  src/core/status.cc
  src/container/stream_format.cc
  src/entropy/range_coder.cc
  src/connectivity/tg_state.cc
  src/connectivity/surface.cc
)
set(SPLINEMESH_FORMAT_DECODER
  src/decoder.cc
  src/inspect.cc
  src/bspline/patch_disc.cc
  src/bspline/parameterization.cc
  src/bspline/surface_fit.cc
  src/bspline/j2k.cc
  src/bspline/control_image.cc
  src/bspline/reconstruct.cc
)
set(SPLINEMESH_FORMAT_ENCODER
  src/encoder.cc
  src/connectivity/manifold.cc
  src/bspline/segmentation.cc
  src/bspline/metis_lock.cc
)
# Coders whose encoder and decoder share one file (shared models and contexts).
set(SPLINEMESH_FORMAT_CODERS
  src/connectivity/tg_coder.cc
  src/connectivity/topology.cc
  src/tg/geometry_tg.cc
  src/bspline/geometry_bspline.cc
  src/bspline/patches_section.cc
  src/bspline/control_section.cc
  src/refine/refine.cc
)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENJPEG REQUIRED IMPORTED_TARGET libopenjp2)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)

add_library(splinemesh_format
  ${SPLINEMESH_FORMAT_COMMON} ${SPLINEMESH_FORMAT_DECODER} ${SPLINEMESH_FORMAT_ENCODER} ${SPLINEMESH_FORMAT_CODERS})
target_include_directories(splinemesh_format
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${METIS_INCLUDE_DIR})
target_link_libraries(splinemesh_format PRIVATE Eigen3::Eigen PkgConfig::OPENJPEG ${METIS_LIBRARY} Threads::Threads)
# Decoded positions must not depend on whether the compiler fuses a multiply
# and an add (the spec forbids fusing).
target_compile_options(splinemesh_format PRIVATE -ffp-contract=off)
# Internal headers, for the library's own tests.
add_library(splinemesh_format_internal INTERFACE)
target_include_directories(splinemesh_format_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(splinemesh_format_internal INTERFACE splinemesh_format)
