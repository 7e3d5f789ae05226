find_package(draco REQUIRED)
add_executable(splinemesh_bench bench_main.cc draco_baseline.cc)
target_link_libraries(splinemesh_bench PRIVATE splinemesh_io splinemesh_format splinemesh_metrics draco::draco)
