# Coverage-guided fuzzers of the input readers (libFuzzer; docs/design/021-fuzzing.md). Built with clang only, in a
# build directory of their own (scripts/fuzz configures build-fuzz/), never beside the g++ build.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FRAMESIM_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
endif()

set(FRAMESIM_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# The library sources the readers need (the readers, the scene sections and what they link against), not the
# whole of src/framesim/: the fuzz build compiles about a fifth of the library. The patterns are globbed, so a name
# that does not exist (yet) is skipped. When a reader gains a dependency the link fails naming the missing symbol;
# add the source that defines it here.
set(FRAMESIM_FUZZ_SOURCE_PATTERNS
  core/*.cpp scenefile/*.cpp
  constitutive/law_kind.cpp
  distance/metric.cpp
  geometry/winding_number.cpp
  io/atomic_file.cpp io/output_stream.cpp io/mesh_reader.cpp io/metaimage.cpp io/metaimage_header.cpp io/nrrd.cpp
  io/ply_reader.cpp
  material/field.cpp material/shape.cpp material/volume_material.cpp
  solve/linear_solver.cpp solve/symmetric_product.cpp solve/two_level_preconditioner.cpp)
list(TRANSFORM FRAMESIM_FUZZ_SOURCE_PATTERNS PREPEND "${PROJECT_SOURCE_DIR}/src/framesim/")
file(GLOB FRAMESIM_FUZZ_LIBRARY_SOURCES CONFIGURE_DEPENDS ${FRAMESIM_FUZZ_SOURCE_PATTERNS})

# The library part with coverage instrumentation (fuzzer-no-link) and the sanitizers; the harness bodies likewise.
add_library(framesim_fuzz_readers STATIC ${FRAMESIM_FUZZ_LIBRARY_SOURCES} harnesses.cpp)
target_include_directories(framesim_fuzz_readers PUBLIC "${PROJECT_SOURCE_DIR}/src" "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(framesim_fuzz_readers PUBLIC ${FRAMESIM_SIMD_FLAGS} ${FRAMESIM_FUZZ_FLAGS}
                                                    -fsanitize=fuzzer-no-link)
target_link_options(framesim_fuzz_readers PUBLIC -fsanitize=address,undefined)
target_link_libraries(framesim_fuzz_readers
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt TBB::tbb PNG::PNG Teem::Teem
         CHOLMOD::CHOLMOD assimp::assimp
  PRIVATE framesim_options)

set(FRAMESIM_FUZZ_TARGETS json_scene nrrd metaimage obj stl ply)
add_custom_target(framesim_fuzzers)
foreach(target ${FRAMESIM_FUZZ_TARGETS})
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE framesim_fuzz_readers framesim_options)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_compile_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  add_dependencies(framesim_fuzzers ${target}_fuzzer)
endforeach()
