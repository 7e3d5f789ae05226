# Mesh file I/O (OBJ / PLY / STL), used by the converter, tests and benchmarks.
add_library(splinemesh_io mesh_io.cc)
target_include_directories(splinemesh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splinemesh_io PUBLIC splinemesh_format)
