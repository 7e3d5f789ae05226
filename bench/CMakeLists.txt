find_package(nlohmann_json 3 REQUIRED)
add_executable(splinemesh_bench bench_main.cc assets.cc bench_util.cc embedded.cc errors.cc paper.cc)
# Not draco::draco directly: libdraco.so exports its own, different copy of
# tinygltf, and whichever library the dynamic linker meets first provides
# every tinygltf symbol; through the libraries, libtinygltf comes first
# (converter/CMakeLists.txt). Draco comes with splinemesh_evaluation.
target_link_libraries(splinemesh_bench PRIVATE splinemesh_evaluation splinemesh_converter splinemesh_io splinemesh_format splinemesh_metrics nlohmann_json::nlohmann_json)

# `cmake --build build --target bench_compare`: splinemesh compare over every
# mesh of ../shared/meshes (outputs in build/compare/<mesh>/) and the summary
# table of mean bit savings.
add_custom_target(bench_compare
  COMMAND splinemesh_bench compare --meshes ${SPLINEMESH_SHARED_DIR}/meshes --out ${CMAKE_BINARY_DIR}/compare
  DEPENDS splinemesh_bench
  USES_TERMINAL
  COMMENT "splinemesh compare over ${SPLINEMESH_SHARED_DIR}/meshes")
