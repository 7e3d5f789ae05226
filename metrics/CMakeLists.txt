# Distortion metrics (Hausdorff, mean, RMS, PSNR, normal angle) through
# Embree's BVH.
find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)
# Scale and per-vertex error helpers (header-only, no Embree).
add_library(splinemesh_scale INTERFACE)
target_include_directories(splinemesh_scale INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splinemesh_scale INTERFACE splinemesh_format)

add_library(splinemesh_metrics distortion.cc)
target_include_directories(splinemesh_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splinemesh_metrics PUBLIC splinemesh_format splinemesh_scale PRIVATE embree Threads::Threads)
