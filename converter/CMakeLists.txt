find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(draco REQUIRED)
find_package(CLI11 REQUIRED)

# Mesh file I/O (OBJ / PLY / STL), used by the converter, tests and benchmarks,
# and where glTF resources may be read from (also the validator's).
add_library(splinemesh_io mesh_io.cc resource_paths.cc)
target_include_directories(splinemesh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splinemesh_io PUBLIC splinemesh_format)

# The product: tinygltf I/O, transcoding (libdraco reads KHR_draco_mesh_compression
# input), the mode and rate choice (measured with metrics/), and the encode,
# decode and info commands. The evaluation code (compare, baselines, renders)
# is in evaluation/.
# libdraco.so exports its own (other) version of tinygltf: an executable must
# load libtinygltf before libdraco (TinyGLTF::TinyGLTF listed before
# draco::draco where an executable links both directly), or tinygltf calls
# resolve to draco's copy.
find_library(MESHOPTIMIZER_LIBRARY meshoptimizer REQUIRED)
find_path(MESHOPTIMIZER_INCLUDE_DIR meshoptimizer.h REQUIRED)
add_library(splinemesh_converter gltf_io.cc gltf_transcode.cc geometry_choice.cc mesh_convert.cc commands.cc
  meshopt_views.cc)
target_include_directories(splinemesh_converter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splinemesh_converter
  PUBLIC splinemesh_io splinemesh_format splinemesh_metrics TinyGLTF::TinyGLTF
  PRIVATE nlohmann_json::nlohmann_json draco::draco ${MESHOPTIMIZER_LIBRARY})
target_include_directories(splinemesh_converter PRIVATE ${MESHOPTIMIZER_INCLUDE_DIR})

add_executable(splinemesh main.cc)
target_link_libraries(splinemesh PRIVATE splinemesh_converter splinemesh_validator splinemesh_evaluation CLI11::CLI11)
# Where `validate` finds the Khronos glTF-Validator by default (npm ci in that folder installs it).
target_compile_definitions(splinemesh PRIVATE SPLINEMESH_KHRONOS_VALIDATOR_DIR="${PROJECT_SOURCE_DIR}/tools/gltf-validator")
install(TARGETS splinemesh)
