cmake_minimum_required(VERSION 3.25)
project(illum VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ILLUM_WERROR "Treat warnings as errors" OFF)
option(ILLUM_BUILD_TESTS "Build the test suite" ON)
option(ILLUM_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
option(ILLUM_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
option(ILLUM_BUILD_BENCH "Build the benchmarks in bench/ (with the tests)" ON)
set(ILLUM_BUILD_PYTHON AUTO CACHE STRING
    "Build the Python module (python/): ON (pybind11 required), OFF, or AUTO (when found)")
set_property(CACHE ILLUM_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
# The library and web/ only, for WebAssembly (scripts/web.sh, under emcmake).
option(ILLUM_WEB "Build the library and the web page with Emscripten" OFF)
option(ILLUM_WEB_THREADS "With ILLUM_WEB: WebAssembly threads (pthreads)" ON)

if(ILLUM_WEB)
  include(cmake/web_dependencies.cmake)
else()
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
# Compressed glTF meshes (KHR_draco_mesh_compression, EXT_meshopt_compression).
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# 16-bit PNG output (stb_image_write has 8 bits only), and OpenEXR output
# and input (Debian libpng-dev, libopenexr-dev).
find_package(PNG REQUIRED)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
endif()

# Tests mix int, float and double freely in expected values, so the library
# alone is held to -Wconversion.
add_library(illum_test_warnings INTERFACE)
target_compile_options(illum_test_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(ILLUM_WERROR)
  target_compile_options(illum_test_warnings INTERFACE -Werror)
endif()
add_library(illum_warnings INTERFACE)
target_link_libraries(illum_warnings INTERFACE illum_test_warnings)
target_compile_options(illum_warnings INTERFACE -Wconversion -Wno-sign-conversion)
if(ILLUM_NATIVE)
  add_compile_options(-march=native)
endif()
# The same floats on every path: no multiply and add fused into one FMA
# where a function built for AVX-512 (the rasterizer's blocks), or
# -march=native, has the instruction and the baseline's SSE2 has not.
add_compile_options(-ffp-contract=off)

# The Python module is for Debian's interpreter, the one Debian's pybind11
# and numpy are for, ahead of any other on PATH (a pyenv's, say).
set(ILLUM_PYTHON OFF)
if(NOT ILLUM_BUILD_PYTHON STREQUAL "OFF")
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  set(ILLUM_PYTHON_FIND QUIET)
  if(ILLUM_BUILD_PYTHON STREQUAL "ON")
    set(ILLUM_PYTHON_FIND REQUIRED)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module ${ILLUM_PYTHON_FIND})
  if(Python3_FOUND)
    find_package(pybind11 CONFIG ${ILLUM_PYTHON_FIND})
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(ILLUM_PYTHON ON)
  endif()
  message(STATUS "illum: Python module ${ILLUM_PYTHON} (${Python3_EXECUTABLE})")
endif()

include(GNUInstallDirs)
add_subdirectory(src)
if(ILLUM_WEB)
  add_subdirectory(web)
  return()
endif()
if(ILLUM_PYTHON)
  # A shared module links libillum.a: its code must be position-independent.
  # Without semantic interposition, -fPIC inlines and optimizes as the
  # default -fPIE does, so the command line loses nothing by it.
  set_target_properties(illum PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(illum PRIVATE -fno-semantic-interposition)
  add_subdirectory(python)
endif()
add_subdirectory(apps)
include(cmake/packaging.cmake)

if(ILLUM_FUZZ)
  add_subdirectory(fuzz)
endif()

if(ILLUM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The llvmpipe comparison shares the tests' GL reference and OSMesa.
  if(ILLUM_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
endif()
