# The EXT_bspline_mesh_compression validator: checks glTF / GLB files that use
# the extension and writes Khronos-style reports. Public headers: validate.h
# (the API) and issues.h (the issue catalog); the others are internal.
find_package(nlohmann_json 3 REQUIRED)

add_library(splinemesh_validator
  issues.cc
  issue_sink.cc
  json_util.cc
  gltf_input.cc
  resources.cc
  rules.cc
  primitive_rules.cc
  accessor_rules.cc
  fallback_rules.cc
  decoded_copy.cc
  khronos.cc
  report.cc
  validate.cc
)
target_include_directories(splinemesh_validator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splinemesh_validator PUBLIC splinemesh_format nlohmann_json::nlohmann_json PRIVATE splinemesh_io)

if(SPLINEMESH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # The top-level file enables testing only after this directory; enable it
  # here too so that gtest_discover_tests registers the tests.
  enable_testing()

  add_executable(validator_test
    test/test_assets.cc
    test/validator_test.cc
    test/rules_test.cc
    test/robustness_test.cc
    test/core_rules_test.cc
    test/corpus_test.cc
  )
  target_link_libraries(validator_test PRIVATE splinemesh_validator GTest::gtest_main)
  target_compile_definitions(validator_test PRIVATE SPLINEMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(validator_test DISCOVERY_TIMEOUT 60)
endif()
