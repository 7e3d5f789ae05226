# libFuzzer targets, one per entry point that reads untrusted bytes:
#
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DSPLINEMESH_FUZZ=ON \
#         -DSPLINEMESH_BUILD_TESTS=OFF -DSPLINEMESH_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz -j2
#   scripts/make-fuzz-corpus.sh build-fuzz build-fuzz/corpus
#   scripts/run-fuzzers.sh build-fuzz build-fuzz/corpus 60     # seconds per target
#
# Everything is built with ASan and UBSan (the top-level file adds them).
set(SPLINEMESH_FUZZERS decode inspect validate gltf_reader mesh_readers)
foreach(name ${SPLINEMESH_FUZZERS})
  add_executable(fuzz_${name} ${name}_fuzzer.cc)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_decode PRIVATE splinemesh_format)
target_link_libraries(fuzz_inspect PRIVATE splinemesh_format)
target_link_libraries(fuzz_validate PRIVATE splinemesh_validator)
target_link_libraries(fuzz_gltf_reader PRIVATE splinemesh_converter)
target_link_libraries(fuzz_mesh_readers PRIVATE splinemesh_io)

# The seed corpus generator (a plain program).
add_executable(make_corpus make_corpus.cc ${PROJECT_SOURCE_DIR}/tests/test_meshes.cc)
target_include_directories(make_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(make_corpus PRIVATE splinemesh_io splinemesh_format splinemesh_scale)
