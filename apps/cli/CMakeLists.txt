find_package(CLI11 REQUIRED)
# The commands (run, validate, weights) as a library: the framesim executable and the Python module both run them.
file(GLOB FRAMESIM_COMMAND_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM FRAMESIM_COMMAND_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
add_library(framesim_commands STATIC ${FRAMESIM_COMMAND_SOURCES})
target_include_directories(framesim_commands PUBLIC "${PROJECT_SOURCE_DIR}/apps")
target_link_libraries(framesim_commands PUBLIC framesim::framesim CLI11::CLI11 PRIVATE framesim_options TBB::tbb)

add_executable(framesim_cli main.cpp)
set_target_properties(framesim_cli PROPERTIES OUTPUT_NAME framesim RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
target_link_libraries(framesim_cli PRIVATE framesim_commands framesim_options TBB::tbb)
install(TARGETS framesim_cli RUNTIME DESTINATION bin)
