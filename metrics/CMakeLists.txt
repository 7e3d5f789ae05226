# Distortion metrics (Hausdorff, mean, RMS, PSNR, normal angle) through
# Embree's BVH.
find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)
add_library(splinemesh_metrics distortion.cc)
target_include_directories(splinemesh_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splinemesh_metrics PUBLIC splinemesh_format PRIVATE embree Threads::Threads)
