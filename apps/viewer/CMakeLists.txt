# framesim-view: the interactive viewer.
#   core/  what the viewer computes without a window (camera, picking, scripted drags, pacing, the displayed surface
#          and its fields, the simulation worker): a static library the unit tests link.
#   *.cpp  the window, OpenGL renderer and Dear ImGui panel.
file(GLOB FRAMESIM_VIEWER_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp")
add_library(framesim_viewer_core STATIC ${FRAMESIM_VIEWER_CORE_SOURCES})
target_include_directories(framesim_viewer_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(framesim_viewer_core PUBLIC framesim::framesim TBB::tbb PRIVATE framesim_options)

find_package(PkgConfig REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
find_package(glfw3 REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(CLI11 REQUIRED)

file(GLOB FRAMESIM_VIEWER_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(framesim_view ${FRAMESIM_VIEWER_SOURCES})
set_target_properties(framesim_view PROPERTIES OUTPUT_NAME framesim-view RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
target_link_libraries(framesim_view PRIVATE framesim_viewer_core framesim_options CLI11::CLI11 glfw PkgConfig::EPOXY
                                            PkgConfig::IMGUI OpenGL::OpenGL ${CMAKE_DL_LIBS})
