# Regenerate the samples: cmake --build build --target make_samples && ./build/samples/make_samples samples
add_executable(make_samples make_samples.cc)
target_link_libraries(make_samples PRIVATE splinemesh_io)
