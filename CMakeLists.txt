cmake_minimum_required(VERSION 3.22)
project(cinesplat VERSION 0.1.0 LANGUAGES C CXX)

# Release unless told otherwise: the CPU renderer and the physics are unusable at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CINE_WERROR "Treat warnings in cinesplat's own code as errors (CI turns this on)" OFF)
option(CINE_BUILD_TESTS "Build the tests and benchmarks" ON)
option(CINE_BUILD_BENCH "Build the benchmarks in tests/bench (the sanitizer builds leave them out)" ON)
option(CINE_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang; scripts/fuzz.sh)" OFF)
# Sanitizers for every target, third-party code included: "address,undefined" or "thread"
# (scripts/sanitize.sh). Such a build keeps assert() and libstdc++'s own checks on, so an
# invariant that breaks fails the test instead of going on silently.
set(CINE_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread | empty")
if(CINE_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CINE_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(CINE_SANITIZE)
  add_compile_options(-fsanitize=${CINE_SANITIZE} -fno-omit-frame-pointer -g1 -UNDEBUG)
  add_link_options(-fsanitize=${CINE_SANITIZE})
  if(CINE_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  if(CINE_SANITIZE MATCHES "address")
    add_compile_definitions(_GLIBCXX_ASSERTIONS)  # bounds-checked operator[] and friends
  endif()
endif()

if(CINE_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage feedback for libFuzzer
endif()
option(CINE_COVERAGE "Source-based coverage (clang): scripts/fuzz.sh --coverage measures the readers' coverage" OFF)
if(CINE_COVERAGE)
  add_compile_options(-fprofile-instr-generate -fcoverage-mapping)
  add_link_options(-fprofile-instr-generate)
endif()

# Warnings for our own targets only; third-party code (glad, imgui backends) is compiled without them.
function(cine_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
  if(CINE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # A unity build (the sanitizer builds) includes each source into a generated one, and GCC then
  # warns about every class of ours holding a type from that source's anonymous namespace, which is
  # only a problem when such a class is shared between sources; one by one, as the plain build
  # compiles them, it is not reported.
  if(CMAKE_UNITY_BUILD)
    target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
  endif()
endfunction()

# ccache, where installed, makes rebuilds and fresh worktrees cheap; it never changes what is built.
find_program(CINE_CCACHE ccache)
if(CINE_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${CINE_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CINE_CCACHE})
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)  # .spz is a gzip stream (Debian's zlib1g-dev)
find_package(zstd REQUIRED)  # .spz version 4 is zstd streams (Debian's libzstd-dev)

# Header-only / plain Debian libraries without CMake configs.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)

add_subdirectory(core)
add_subdirectory(gpu)
add_subdirectory(ui)
add_subdirectory(app)

if(CINE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
