# Evaluation, apart from the product: `splinemesh compare` and the bench link
# it. The baselines (libdraco, meshoptimizer and zstd, a Karni-Gotsman
# spectral coder), the rate-distortion runs, gnuplot plots and Embree renders
# (labelled through cairo).
find_package(nlohmann_json 3 REQUIRED)
find_package(draco REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_library(MESHOPTIMIZER_LIBRARY meshoptimizer REQUIRED)
find_path(MESHOPTIMIZER_INCLUDE_DIR meshoptimizer.h REQUIRED)

add_library(splinemesh_evaluation attribute_compare.cc baselines.cc compare.cc compare_command.cc render.cc spectral.cc)
target_include_directories(splinemesh_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${MESHOPTIMIZER_INCLUDE_DIR} ${METIS_INCLUDE_DIR})
target_link_libraries(splinemesh_evaluation
  PUBLIC splinemesh_converter splinemesh_metrics
  PRIVATE nlohmann_json::nlohmann_json draco::draco embree PkgConfig::PNG PkgConfig::CAIRO PkgConfig::ZSTD ${MESHOPTIMIZER_LIBRARY}
          Threads::Threads Eigen3::Eigen splinemesh_format_internal ${METIS_LIBRARY})
