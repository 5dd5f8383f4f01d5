find_package(GTest REQUIRED)
include(GoogleTest)

# Files named *_slow_test.cpp form a separate executable whose tests carry the CTest label "slow";
# the default run (scripts/test) excludes them, CI runs them when time allows.
file(GLOB_RECURSE FRAMESIM_ALL_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
set(FRAMESIM_TEST_SOURCES "")
set(FRAMESIM_SLOW_TEST_SOURCES "")
set(FRAMESIM_SUPPORT_SOURCES "")
set(FRAMESIM_TSAN_SOURCES "")
foreach(f ${FRAMESIM_ALL_TEST_SOURCES})
  if(f MATCHES "/apps/viewer/" AND NOT TARGET framesim_viewer_core)
    continue() # the viewer is not built (FRAMESIM_BUILD_VIEWER=OFF)
  elseif(f MATCHES "/tsan/")
    list(APPEND FRAMESIM_TSAN_SOURCES ${f})
  elseif(f MATCHES "/support/")
    list(APPEND FRAMESIM_SUPPORT_SOURCES ${f})
  elseif(f MATCHES "_slow_test\\.cpp$")
    list(APPEND FRAMESIM_SLOW_TEST_SOURCES ${f})
  else()
    list(APPEND FRAMESIM_TEST_SOURCES ${f})
  endif()
endforeach()

add_library(framesim_test_support STATIC ${FRAMESIM_SUPPORT_SOURCES})
target_include_directories(framesim_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(framesim_test_support PUBLIC framesim::framesim GTest::gtest PRIVATE framesim_options PNG::PNG)
target_compile_definitions(framesim_test_support PUBLIC FRAMESIM_PYTHON="/usr/bin/python3")
# The paths of this checkout and build are seen by support/paths.cpp alone, so that the other test objects do not
# depend on where the tree lives (a second checkout compiles them to the same objects, which ccache can share).
set_source_files_properties(support/paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "FRAMESIM_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";$<$<TARGET_EXISTS:framesim_cli>:FRAMESIM_CLI=\"$<TARGET_FILE:framesim_cli>\">;$<$<TARGET_EXISTS:framesim_view>:FRAMESIM_VIEW=\"$<TARGET_FILE:framesim_view>\">")

function(framesim_add_test_executable name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE framesim_test_support framesim_options GTest::gtest_main TBB::tbb)
  if(TARGET framesim_cli)
    add_dependencies(${name} framesim_cli)
  endif()
  if(TARGET framesim_viewer_core)
    target_link_libraries(${name} PRIVATE framesim_viewer_core)
    add_dependencies(${name} framesim_view)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${label}")
endfunction()

framesim_add_test_executable(framesim_tests unit ${FRAMESIM_TEST_SOURCES})
# The reader fuzzers' harness bodies (fuzz/harnesses.hpp), which tests/fuzz/ replays over their corpus.
target_sources(framesim_tests PRIVATE "${PROJECT_SOURCE_DIR}/fuzz/harnesses.cpp")
target_include_directories(framesim_tests PRIVATE "${PROJECT_SOURCE_DIR}/fuzz")
if(FRAMESIM_SLOW_TEST_SOURCES)
  framesim_add_test_executable(framesim_slow_tests slow ${FRAMESIM_SLOW_TEST_SOURCES})
endif()

# The layout of docs/architecture.md: includes point up the layer table, files under 600 lines, no references to
# documents outside the repository, comments that speak of the code.
add_test(NAME Layout.Check COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layout ${PROJECT_SOURCE_DIR})
set_tests_properties(Layout.Check PROPERTIES LABELS unit)

# ThreadSanitizer on what threads share outside TBB's loops (teem's error state behind io/nrrd.cpp's lock, the
# logger): its own executable, compiled from those sources with -fsanitize=thread (TSan cannot share a process with
# ASan, or check code compiled without it), run by the default tests. Not in the ASan build.
if(FRAMESIM_TSAN_SOURCES AND NOT FRAMESIM_SANITIZE)
  set(FRAMESIM_TSAN_LIBRARY_SOURCES src/framesim/core/log.cpp src/framesim/core/error.cpp src/framesim/io/nrrd.cpp
                                    src/framesim/io/atomic_file.cpp src/framesim/io/output_stream.cpp)
  list(TRANSFORM FRAMESIM_TSAN_LIBRARY_SOURCES PREPEND "${PROJECT_SOURCE_DIR}/")
  add_executable(framesim_tsan_tests ${FRAMESIM_TSAN_SOURCES} ${FRAMESIM_TSAN_LIBRARY_SOURCES})
  target_include_directories(framesim_tsan_tests PRIVATE "${PROJECT_SOURCE_DIR}/src")
  target_compile_options(framesim_tsan_tests PRIVATE -fsanitize=thread -O1 -g)
  target_link_options(framesim_tsan_tests PRIVATE -fsanitize=thread)
  target_link_libraries(framesim_tsan_tests PRIVATE framesim_options GTest::gtest GTest::gtest_main Eigen3::Eigen
                        spdlog::spdlog fmt::fmt Teem::Teem)
  gtest_discover_tests(framesim_tsan_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;tsan"
                       ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")
endif()
