# Teem's own CMake config in Debian 12 is broken (it points at files that do not exist), so we
# locate the header and the single libteem library directly and expose an imported target.
find_path(Teem_INCLUDE_DIR NAMES teem/nrrd.h)
find_library(Teem_LIBRARY NAMES teem)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Teem REQUIRED_VARS Teem_LIBRARY Teem_INCLUDE_DIR)
if(Teem_FOUND AND NOT TARGET Teem::Teem)
  add_library(Teem::Teem UNKNOWN IMPORTED)
  set_target_properties(Teem::Teem PROPERTIES
    IMPORTED_LOCATION "${Teem_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${Teem_INCLUDE_DIR}")
endif()
mark_as_advanced(Teem_INCLUDE_DIR Teem_LIBRARY)
