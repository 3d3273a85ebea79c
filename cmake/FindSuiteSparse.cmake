# FindSuiteSparse: SuiteSparse 5.x as packaged by Debian (libsuitesparse-dev) ships no CMake
# configuration for CHOLMOD/UMFPACK, so we locate the headers and libraries here.
# Defines the imported targets SuiteSparse::CHOLMOD and SuiteSparse::UMFPACK.
include(FindPackageHandleStandardArgs)
find_path(SuiteSparse_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparse_CHOLMOD_LIBRARY cholmod)
find_library(SuiteSparse_UMFPACK_LIBRARY umfpack)
find_library(SuiteSparse_CONFIG_LIBRARY suitesparseconfig)
find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_CHOLMOD_LIBRARY SuiteSparse_UMFPACK_LIBRARY
                SuiteSparse_CONFIG_LIBRARY)
if(SuiteSparse_FOUND)
  if(NOT TARGET SuiteSparse::Config)
    add_library(SuiteSparse::Config UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::Config PROPERTIES IMPORTED_LOCATION "${SuiteSparse_CONFIG_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
  endif()
  foreach(comp CHOLMOD UMFPACK)
    if(NOT TARGET SuiteSparse::${comp})
      add_library(SuiteSparse::${comp} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${comp} PROPERTIES
        IMPORTED_LOCATION "${SuiteSparse_${comp}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES SuiteSparse::Config)
    endif()
  endforeach()
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR SuiteSparse_CHOLMOD_LIBRARY SuiteSparse_UMFPACK_LIBRARY
                 SuiteSparse_CONFIG_LIBRARY)
