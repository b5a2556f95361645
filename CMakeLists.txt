cmake_minimum_required(VERSION 3.25)
project(loom VERSION 0.1.0 LANGUAGES CXX)

# Release by default: every user-facing job (simulation, fitting, rendering) is compute bound.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LOOM_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(LOOM_FLOAT_AS_DOUBLE "Make loom::Float a double instead of a float" OFF)
option(LOOM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(LOOM_BUILD_BENCH "Build the Google Benchmark kernels" ON)
option(LOOM_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (clang; docs/fuzzing.md)" OFF)
option(LOOM_BUILD_PYTHON "Build the Python module loom into build/python (docs/python.md)" ON)
if(LOOM_BUILD_FUZZ)
    set(LOOM_BUILD_PYTHON OFF)  # the fuzz build's sanitizers do not load into Python
endif()
# Debian's interpreter, whose numpy, matplotlib and pytest are Debian packages
# (scripts/setup.sh), for the module, its tests and the plot scripts' tests; another
# with -DPython3_EXECUTABLE.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter")
endif()
# The libraries go into the Python extension too, a shared object.
if(LOOM_BUILD_PYTHON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Flag targets, linked privately by every Loom target (pbrt-v4's pbrt_warnings/pbrt_opt idea).
add_library(loom_warnings INTERFACE)
target_compile_options(loom_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused
    -Woverloaded-virtual -Wformat=2 -Wimplicit-fallthrough
    $<$<BOOL:${LOOM_WERROR}>:-Werror>)
add_library(loom_options INTERFACE)
target_compile_definitions(loom_options INTERFACE
    $<$<BOOL:${LOOM_FLOAT_AS_DOUBLE}>:LOOM_FLOAT_AS_DOUBLE>)
# No errno from math functions: lets sqrt and friends vectorise; Loom never reads errno.
target_compile_options(loom_options INTERFACE -fno-math-errno)

find_package(TBB REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_path(PCG_INCLUDE_DIR pcg_random.hpp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(pugixml REQUIRED)
find_package(JPEG REQUIRED)
find_package(PNG REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)

# The fuzz build (scripts/fuzz.sh, build-fuzz/): every Loom target instrumented for
# libFuzzer's coverage and checked by ASan and UBSan; fuzz/ links the targets' main.
if(LOOM_BUILD_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "LOOM_BUILD_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
        -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

# One target per module; dependencies point one way (DESIGN.md).
add_subdirectory(src/loom/core)
add_subdirectory(src/loom/math)
add_subdirectory(src/loom/fiber)
add_subdirectory(src/loom/sim2d)
add_subdirectory(src/loom/fit)
add_subdirectory(src/loom/yarn)
add_subdirectory(src/loom/render)
add_subdirectory(src/loom/inverse)
add_subdirectory(src/loom/predict)
add_subdirectory(src/loom/io)
add_subdirectory(src/loom/serve)
add_subdirectory(apps/loom)
if(LOOM_BUILD_PYTHON)
    add_subdirectory(python)
endif()

# Fixtures shared by the tests and the benchmarks (tests/support/CMakeLists.txt).
if(LOOM_BUILD_TESTS OR LOOM_BUILD_BENCH)
    add_subdirectory(tests/support)
endif()
if(LOOM_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(LOOM_BUILD_BENCH)
    find_package(benchmark REQUIRED)
    add_subdirectory(bench)
endif()
if(LOOM_BUILD_FUZZ)
    add_subdirectory(fuzz)
endif()
