add_subdirectory(cli)
if(FRAMESIM_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
