find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(draco REQUIRED)
find_package(CLI11 REQUIRED)

# Mesh file I/O (OBJ / PLY / STL), used by the converter, tests and benchmarks.
add_library(splinemesh_io mesh_io.cc)
target_include_directories(splinemesh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splinemesh_io PUBLIC splinemesh_format)

# glTF side: tinygltf I/O, transcoding, the subcommands.
find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_library(MESHOPTIMIZER_LIBRARY meshoptimizer REQUIRED)
find_path(MESHOPTIMIZER_INCLUDE_DIR meshoptimizer.h REQUIRED)

# glTF side: tinygltf I/O, transcoding, the subcommands; compare with its
# baselines (Draco, meshoptimizer + zstd), renders and plots.
add_library(splinemesh_converter gltf_io.cc gltf_transcode.cc geometry_choice.cc mesh_convert.cc commands.cc
  baselines.cc compare.cc render.cc spectral.cc)
target_include_directories(splinemesh_converter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${MESHOPTIMIZER_INCLUDE_DIR} ${METIS_INCLUDE_DIR})
target_link_libraries(splinemesh_converter
  PUBLIC splinemesh_io splinemesh_format splinemesh_metrics TinyGLTF::TinyGLTF
  PRIVATE nlohmann_json::nlohmann_json draco::draco embree PkgConfig::PNG PkgConfig::ZSTD ${MESHOPTIMIZER_LIBRARY}
          Threads::Threads Eigen3::Eigen splinemesh_format_internal ${METIS_LIBRARY})

add_executable(splinemesh main.cc)
target_link_libraries(splinemesh PRIVATE splinemesh_converter splinemesh_validator CLI11::CLI11)
install(TARGETS splinemesh)
