cmake_minimum_required(VERSION 3.25)
project(raybundle VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RB_WERROR "Treat warnings as errors" OFF)
option(RB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RB_BUILD_TESTS "Build the GoogleTest suite" ON)
# The slow and MPI test programs run in the optimized build (scripts/test.sh);
# the sanitizer configuration leaves them out, which spares CI their compile.
option(RB_BUILD_SLOW_TESTS "Build the test programs labelled slow and mpi (needs RB_BUILD_TESTS)" ON)
option(RB_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(RB_BUILD_PYTHON "Build the Python module (pybind11) and its pytest suite" ON)
option(RB_FUZZ "Build the libFuzzer programs of the scene readers (clang only; fuzz/; implies RB_SANITIZE)" OFF)
if(RB_FUZZ)
  set(RB_SANITIZE ON CACHE BOOL "" FORCE)
endif()
# CI turns this on (scripts/test.sh): a build from scratch parses each
# library's headers once per batch instead of once per file. Off by default,
# since a one-file change then recompiles its whole batch. Test programs are
# always compiled file by file (their file-local helpers share names).
option(RB_UNITY_BUILD "Compile the libraries and the CLI in batches (CMake unity build)" OFF)
option(RB_MPI "Run the chains of a render as MPI ranks under mpirun (Open MPI; docs/cluster.md)" ON)
# Empty by default: the compiler's baseline (x86-64: SSE2), which runs on any
# machine of the architecture. x86-64-v3 (AVX2, FMA, 2013 and later) lets our
# own loops use 8-wide vectors and FMA; Embree picks its kernels at run time
# either way. The images then differ from the baseline's in the last bits,
# and the same seed gives the same image only within one setting
# (docs/performance.md).
set(RB_ARCH "" CACHE STRING "Instruction set for our code, passed as -march (e.g. x86-64-v3); empty: the baseline")
if(RB_ARCH)
  add_compile_options(-march=${RB_ARCH})
endif()

# Warnings apply to our targets only, through this interface library.
add_library(rb_warnings INTERFACE)
target_compile_options(rb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wdouble-promotion -Wno-missing-field-initializers)
# GCC 12 reports std::string concatenation at -O2 as overlapping memcpy
# (-Wrestrict false positive, GCC bug 105329); the warning is not actionable there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(rb_warnings INTERFACE -Wno-restrict)
endif()
if(RB_WERROR)
  target_compile_options(rb_warnings INTERFACE -Werror)
endif()
if(RB_FUZZ)
  # Every library is instrumented for coverage; only the fuzz_* programs get
  # libFuzzer's main, so the tests of the same build run as usual.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(RB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_path(PCG_INCLUDE_DIR pcg_random.hpp REQUIRED)
if(RB_MPI)
  # The C API only: Open MPI's deprecated C++ bindings stay out of our headers.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

if(RB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # What the slow, Python and MPI tests run (labels slow|python|mpi), so the
  # optimized stage of scripts/test.sh builds only those; every other test
  # runs in the sanitizer build, which compiles everything.
  add_custom_target(rb_slow_suite)
  # What every test program links: GoogleTest's main, and its header
  # precompiled once per program. Parsing gtest.h is about 1.9 s of each test
  # file's 2.7 s floor under clang with the sanitizers (docs/performance.md,
  # "Build time").
  add_library(rb_test_main INTERFACE)
  target_link_libraries(rb_test_main INTERFACE GTest::gtest_main)
  target_precompile_headers(rb_test_main INTERFACE <gtest/gtest.h>)
endif()

if(RB_BUILD_PYTHON)
  # The module is a shared library that links the static rb_* libraries.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

include(cmake/RbModule.cmake)
add_subdirectory(src/rb)
add_subdirectory(apps)
add_subdirectory(fuzz)
if(RB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(RB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(RB_BUILD_TESTS)
  add_subdirectory(tests)
endif()
