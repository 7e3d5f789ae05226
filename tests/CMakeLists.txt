find_package(GTest REQUIRED)
include(GoogleTest)

# Links the decoder-only library and nothing else of ours.
add_executable(decoder_only_test decoder_only_test.cc)
target_link_libraries(decoder_only_test PRIVATE splinemesh_decoder GTest::gtest_main)
target_compile_definitions(decoder_only_test PRIVATE SPLINEMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(decoder_only_test DISCOVERY_TIMEOUT 60)
# Unreferenced functions are dropped, so that the symbol check below sees what
# a decoder-only program really holds.
target_link_options(decoder_only_test PRIVATE -Wl,--gc-sections)
add_test(NAME DecoderOnly.NoEncoderSymbols
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_decoder_symbols.sh $<TARGET_FILE:splinemesh_decoder>
          $<TARGET_FILE:decoder_only_test>)

if(SPLINEMESH_DECODER_ONLY)
  return()
endif()

find_package(nlohmann_json 3 REQUIRED)

set(SPLINEMESH_TEST_DEFINES
  SPLINEMESH_SHARED_DIR="${SPLINEMESH_SHARED_DIR}"
  SPLINEMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_library(splinemesh_test_support STATIC test_meshes.cc khronos_validator.cc)
target_link_libraries(splinemesh_test_support PUBLIC splinemesh_format PRIVATE splinemesh_scale nlohmann_json::nlohmann_json)
target_compile_definitions(splinemesh_test_support PUBLIC ${SPLINEMESH_TEST_DEFINES})
target_include_directories(splinemesh_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Codec library only: fast, and what the sanitizer job builds.
add_executable(format_test format_test.cc robustness_test.cc golden_test.cc)
target_link_libraries(format_test PRIVATE splinemesh_test_support splinemesh_format_internal GTest::gtest_main)
gtest_discover_tests(format_test DISCOVERY_TIMEOUT 60)

add_executable(stages_test stages_test.cc)
target_link_libraries(stages_test PRIVATE splinemesh_test_support splinemesh_format_internal GTest::gtest_main)
gtest_discover_tests(stages_test DISCOVERY_TIMEOUT 60)

add_executable(bspline_test bspline_test.cc)
target_link_libraries(bspline_test PRIVATE splinemesh_test_support splinemesh_format_internal splinemesh_io splinemesh_scale GTest::gtest_main)
gtest_discover_tests(bspline_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
add_executable(attributes_test attributes_test.cc)
target_link_libraries(attributes_test PRIVATE splinemesh_test_support splinemesh_format GTest::gtest_main)
gtest_discover_tests(attributes_test DISCOVERY_TIMEOUT 60)
add_executable(refine_test refine_test.cc)
target_link_libraries(refine_test PRIVATE splinemesh_test_support splinemesh_format_internal splinemesh_io splinemesh_scale GTest::gtest_main)
gtest_discover_tests(refine_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(TARGET splinemesh_converter)
  add_executable(io_test mesh_io_test.cc shared_meshes_test.cc)
  target_link_libraries(io_test PRIVATE splinemesh_test_support splinemesh_io GTest::gtest_main)
  gtest_discover_tests(io_test DISCOVERY_TIMEOUT 60)

  add_executable(converter_test converter_test.cc)
  target_link_libraries(converter_test PRIVATE splinemesh_test_support splinemesh_converter splinemesh_validator GTest::gtest_main)
  gtest_discover_tests(converter_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

  add_executable(geometry_choice_test geometry_choice_test.cc)
  target_link_libraries(geometry_choice_test PRIVATE splinemesh_test_support splinemesh_converter GTest::gtest_main)
  gtest_discover_tests(geometry_choice_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

  add_executable(compare_test compare_test.cc)
  target_link_libraries(compare_test PRIVATE splinemesh_test_support splinemesh_evaluation nlohmann_json::nlohmann_json GTest::gtest_main)
  gtest_discover_tests(compare_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

  add_executable(metrics_crosscheck_test metrics_crosscheck_test.cc)
  target_link_libraries(metrics_crosscheck_test PRIVATE splinemesh_test_support splinemesh_io splinemesh_metrics GTest::gtest_main)
  gtest_discover_tests(metrics_crosscheck_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

  add_executable(cli_test cli_test.cc)
  target_link_libraries(cli_test PRIVATE splinemesh_test_support splinemesh_io nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(cli_test PRIVATE SPLINEMESH_CLI="$<TARGET_FILE:splinemesh>")
  add_dependencies(cli_test splinemesh)
  gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60)
endif()

add_executable(metrics_test metrics_test.cc)
target_link_libraries(metrics_test PRIVATE splinemesh_test_support splinemesh_metrics GTest::gtest_main)
gtest_discover_tests(metrics_test DISCOVERY_TIMEOUT 60)

# The WebAssembly decoder under Node and the three.js plugin and viewer in
# headless Chromium (web/test/). They need web/dist (web/build-wasm.sh), web's
# npm packages and chromium (scripts/install-deps.sh --wasm); without them
# they are skipped, unless SPLINEMESH_REQUIRE_WEB is set (CI sets it). The
# Node test also replays the damaged streams of the robustness suite, which
# Web.DamageCorpus writes with the native decoder's outcomes.
find_program(SPLINEMESH_NODE node)
if(SPLINEMESH_NODE)
  add_test(NAME Web.DamageCorpus
    COMMAND sh -c "rm -rf \"$1\" && SPLINEMESH_DAMAGE_CORPUS=\"$1\" \"$2\" --gtest_filter='Robustness.*'"
            sh ${CMAKE_BINARY_DIR}/damage-corpus $<TARGET_FILE:format_test>)
  set_tests_properties(Web.DamageCorpus PROPERTIES FIXTURES_SETUP damage_corpus)
  add_test(NAME Web.NodeDecoder
    COMMAND ${SPLINEMESH_NODE} ${PROJECT_SOURCE_DIR}/web/test/node_decode_test.js ${PROJECT_SOURCE_DIR}/web/dist
            ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/damage-corpus)
  set_tests_properties(Web.NodeDecoder PROPERTIES FIXTURES_REQUIRED damage_corpus SKIP_RETURN_CODE 77 TIMEOUT 600)
  add_test(NAME Web.Browser
    COMMAND ${SPLINEMESH_NODE} ${PROJECT_SOURCE_DIR}/web/test/browser_test.js $<TARGET_FILE:splinemesh>
            ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/web-screenshots)
  set_tests_properties(Web.Browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
