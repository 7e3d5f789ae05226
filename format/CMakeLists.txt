# The codec library: no glTF dependency. Sources by pipeline stage (see
# format/src/README.md). The decoder's sources form a library of their own
# (splinemesh_decoder: OpenJPEG and Eigen's headers, no METIS, no encoder
# stage; SPLINEMESH_DECODER_ONLY builds it alone); the full library
# (splinemesh_format) adds the encoder's.
set(SPLINEMESH_FORMAT_DECODER
  src/core/status.cc
  src/container/stream_format.cc
  src/entropy/range_coder.cc
  src/connectivity/tg_state.cc
  src/connectivity/surface.cc
  src/decoder.cc
  src/inspect.cc
  src/bspline/patch_disc.cc
  src/bspline/parameterization.cc
  src/bspline/surface_fit.cc
  src/bspline/j2k_decoder.cc
  src/bspline/control_image.cc
  src/bspline/reconstruct.cc
  src/bspline/geometry_bspline_decoder.cc
  # Coders whose encoder and decoder share one file (shared models and
  # contexts); their encoder halves need nothing the decoder does not.
  src/connectivity/tg_coder.cc
  src/connectivity/topology.cc
  src/tg/geometry_tg.cc
  src/bspline/patches_section.cc
  src/bspline/control_section.cc
  src/refine/refine.cc
  src/attributes/attributes.cc
)
set(SPLINEMESH_FORMAT_ENCODER
  src/encoder.cc
  src/connectivity/manifold.cc
  src/bspline/segmentation.cc
  src/bspline/metis_lock.cc
  src/bspline/geometry_bspline.cc
  src/bspline/j2k_encoder.cc
  src/bspline/surface_fit_encoder.cc
)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
if(EMSCRIPTEN)
  # The WebAssembly build (web/build-wasm.sh) links OpenJPEG built with
  # emscripten from Debian's source package; OPENJPEG_WASM_PREFIX holds it.
  set(OPENJPEG_WASM_PREFIX "" CACHE PATH "OpenJPEG built for WebAssembly (include/, lib/libopenjp2.a)")
  add_library(openjp2_wasm STATIC IMPORTED)
  set_target_properties(openjp2_wasm PROPERTIES
    IMPORTED_LOCATION "${OPENJPEG_WASM_PREFIX}/lib/libopenjp2.a"
    INTERFACE_INCLUDE_DIRECTORIES "${OPENJPEG_WASM_PREFIX}/include/openjpeg-2.5")
  add_library(PkgConfig::OPENJPEG ALIAS openjp2_wasm)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OPENJPEG REQUIRED IMPORTED_TARGET libopenjp2)
endif()

add_library(splinemesh_decoder ${SPLINEMESH_FORMAT_DECODER})
target_include_directories(splinemesh_decoder
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(splinemesh_decoder PRIVATE Eigen3::Eigen PkgConfig::OPENJPEG Threads::Threads)

# Decoded positions must not depend on whether the compiler fuses a multiply
# and an add (the spec forbids fusing).
target_compile_options(splinemesh_decoder PRIVATE -ffp-contract=off)
# One section per function, so that a decoder-only program linked with
# --gc-sections drops the encoder halves of the shared coders (tests/check_decoder_symbols.sh).
target_compile_options(splinemesh_decoder PRIVATE -ffunction-sections -fdata-sections)

# The encoder (everything else) needs METIS; not built with SPLINEMESH_DECODER_ONLY.
if(SPLINEMESH_DECODER_ONLY)
  return()
endif()
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
add_library(splinemesh_format ${SPLINEMESH_FORMAT_ENCODER})
target_include_directories(splinemesh_format
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${METIS_INCLUDE_DIR})
target_link_libraries(splinemesh_format PUBLIC splinemesh_decoder
  PRIVATE Eigen3::Eigen PkgConfig::OPENJPEG ${METIS_LIBRARY} Threads::Threads)
target_compile_options(splinemesh_format PRIVATE -ffp-contract=off)
# Internal headers, for the library's own tests.
add_library(splinemesh_format_internal INTERFACE)
target_include_directories(splinemesh_format_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(splinemesh_format_internal INTERFACE splinemesh_format)
