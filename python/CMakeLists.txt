# The Python module framesim: the compiled core _framesim (pybind11) and the package around it, laid out in
# ${PROJECT_BINARY_DIR}/python/framesim so that PYTHONPATH=build/python imports it without installing (docs/python.md).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3) # Debian's, with python3-numpy; not a pyenv on PATH
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(FRAMESIM_PYTHON_PACKAGE "${PROJECT_BINARY_DIR}/python/framesim")
file(GLOB FRAMESIM_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
pybind11_add_module(framesim_python MODULE ${FRAMESIM_PYTHON_SOURCES})
set_target_properties(framesim_python PROPERTIES OUTPUT_NAME _framesim LIBRARY_OUTPUT_DIRECTORY "${FRAMESIM_PYTHON_PACKAGE}")
target_link_libraries(framesim_python PRIVATE framesim_commands framesim::framesim framesim_options TBB::tbb)

# The pure-Python part of the package, copied next to the extension at every build.
file(GLOB FRAMESIM_PYTHON_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/framesim/*.py")
set(copied)
foreach(file ${FRAMESIM_PYTHON_FILES})
  get_filename_component(name "${file}" NAME)
  add_custom_command(OUTPUT "${FRAMESIM_PYTHON_PACKAGE}/${name}"
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different "${file}" "${FRAMESIM_PYTHON_PACKAGE}/${name}"
                     DEPENDS "${file}" COMMENT "framesim package: ${name}")
  list(APPEND copied "${FRAMESIM_PYTHON_PACKAGE}/${name}")
endforeach()
add_custom_target(framesim_python_package ALL DEPENDS ${copied})
add_dependencies(framesim_python framesim_python_package)

# cmake --install: the package into <prefix>/${FRAMESIM_PYTHON_INSTALL_DIR} (add that to PYTHONPATH).
set(FRAMESIM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the Python package framesim, relative to the prefix")
install(TARGETS framesim_python LIBRARY DESTINATION "${FRAMESIM_PYTHON_INSTALL_DIR}/framesim")
install(FILES ${FRAMESIM_PYTHON_FILES} DESTINATION "${FRAMESIM_PYTHON_INSTALL_DIR}/framesim")

# The pytest suite (python/tests, the examples at small size among them), run by ctest and so by scripts/test.
if(FRAMESIM_BUILD_TESTS)
  add_test(NAME PythonModule.Pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/tests"
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(PythonModule.Pytest PROPERTIES
    LABELS unit TIMEOUT 900
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_BINARY_DIR}/python;FRAMESIM_EXAMPLES=${PROJECT_SOURCE_DIR}/examples;FRAMESIM_CLI=$<TARGET_FILE:framesim_cli>;FRAMESIM_BUILD=${PROJECT_BINARY_DIR}")
endif()
