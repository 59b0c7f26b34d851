cmake_minimum_required(VERSION 3.25)
project(lumis VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Physical illumination for augmented reality")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static SDK libraries also go into shared modules (the osgdb_gltf plug-in).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache makes the 2-core CI rebuilds cheap; it is optional.
find_program(LUMIS_CCACHE ccache)
if(LUMIS_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${LUMIS_CCACHE})
endif()

option(LUMIS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LUMIS_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(LUMIS_WERROR "Treat warnings as errors" OFF)
# libFuzzer targets (fuzz/): clang only; the whole tree is then instrumented for them.
option(LUMIS_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(LUMIS_BUILD_FUZZERS)
  include(fuzz/instrumentation.cmake)
endif()

# One warning set for every lumis target (not for third-party code).
add_library(lumis_warnings INTERFACE)
target_compile_options(lumis_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  $<$<BOOL:${LUMIS_WERROR}>:-Werror>)

set(LUMIS_DATA_DIR ${PROJECT_SOURCE_DIR}/data)

add_subdirectory(sdk)
add_subdirectory(cli)
add_subdirectory(editor)
if(LUMIS_BUILD_TESTS OR LUMIS_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)
endif()
include(cmake/LumisInstall.cmake)

if(LUMIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LUMIS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(LUMIS_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
