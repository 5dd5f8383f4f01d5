cmake_minimum_required(VERSION 3.22)
project(framesim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FRAMESIM_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(FRAMESIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FRAMESIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FRAMESIM_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(FRAMESIM_BUILD_APPS "Build the command-line tool" ON)
option(FRAMESIM_BUILD_VIEWER "Build the interactive viewer framesim-view (GLFW, OpenGL 3.3, Dear ImGui)" ON)
option(FRAMESIM_BUILD_PYTHON "Build the Python module framesim (pybind11, against Debian's /usr/bin/python3)" ON)
option(FRAMESIM_FUZZERS "Build the libFuzzer harnesses of the input readers (clang only; scripts/fuzz)" OFF)

set(FRAMESIM_SIMD "auto" CACHE STRING
    "Compile for x86-64-v3 (AVX2, FMA): auto (when the compiler and the machine building it support it), on, off")
set_property(CACHE FRAMESIM_SIMD PROPERTY STRINGS auto on off)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(Teem REQUIRED)
find_package(CHOLMOD REQUIRED)
find_package(assimp REQUIRED) # surface meshes (OBJ, STL, PLY) for the Geometry stage

# Warnings and sanitizers apply to every framesim target through this interface library.
add_library(framesim_options INTERFACE)
target_compile_options(framesim_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                  -Wold-style-cast -Wcast-align)
if(FRAMESIM_WERROR)
  target_compile_options(framesim_options INTERFACE -Werror)
endif()
if(FRAMESIM_SANITIZE)
  target_compile_options(framesim_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined)
  target_link_options(framesim_options INTERFACE -fsanitize=address,undefined)
endif()

if(FRAMESIM_BUILD_PYTHON)
  if(NOT FRAMESIM_BUILD_APPS)
    message(FATAL_ERROR "FRAMESIM_BUILD_PYTHON needs FRAMESIM_BUILD_APPS (the module runs the CLI's commands)")
  endif()
  # The extension module links the static libraries: they must be position independent.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

file(GLOB_RECURSE FRAMESIM_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/framesim/*.cpp")
add_library(framesim ${FRAMESIM_SOURCES})
add_library(framesim::framesim ALIAS framesim)
target_include_directories(framesim PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
# PUBLIC: every target that sees framesim's Eigen types must agree on their alignment (docs/performance.md).
include(FramesimSimd)
framesim_simd_flags(FRAMESIM_SIMD_FLAGS)
target_compile_options(framesim PUBLIC ${FRAMESIM_SIMD_FLAGS})
target_link_libraries(framesim
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt
  PRIVATE framesim_options TBB::tbb PNG::PNG Teem::Teem CHOLMOD::CHOLMOD assimp::assimp)

if(FRAMESIM_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(FRAMESIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FRAMESIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(FRAMESIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(FRAMESIM_FUZZERS)
  add_subdirectory(fuzz)
endif()
