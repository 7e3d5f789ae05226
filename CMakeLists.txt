cmake_minimum_required(VERSION 3.20)
project(splinemesh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPLINEMESH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPLINEMESH_BUILD_BENCHMARKS "Build the benchmarks (needs libdraco-dev, libbenchmark-dev)" ON)
option(SPLINEMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(SPLINEMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

# Where the third-party test data lives (read at test time, never copied).
set(SPLINEMESH_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "Shared meshes and glTF assets")

add_subdirectory(format)
add_subdirectory(metrics)
add_subdirectory(converter)
add_subdirectory(evaluation)
add_subdirectory(validator)
add_subdirectory(samples)

if(SPLINEMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPLINEMESH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
