# FindSuiteSparse.cmake
# Debian's SuiteSparse 5.12 (libsuitesparse-dev) ships neither CMake config files nor pkg-config
# files. This module finds its headers and libraries and defines imported targets:
#
#   SuiteSparse::Config  SuiteSparse::AMD  SuiteSparse::COLAMD  SuiteSparse::CAMD
#   SuiteSparse::CCOLAMD SuiteSparse::CHOLMOD SuiteSparse::UMFPACK SuiteSparse::SPQR
#   SuiteSparse::BTF SuiteSparse::KLU
#
# Components: UMFPACK, CHOLMOD, SPQR, KLU (each pulls in what it links against).
# Result variables: SuiteSparse_FOUND, SuiteSparse_INCLUDE_DIR, SuiteSparse_<C>_FOUND.

include(FindPackageHandleStandardArgs)

find_path(SuiteSparse_INCLUDE_DIR NAMES SuiteSparse_config.h
          PATH_SUFFIXES suitesparse)
find_package(BLAS QUIET)
find_package(LAPACK QUIET)

function(_hyperarm_ss_lib target libname header deps)
  string(TOUPPER "${libname}" upper)
  find_library(SuiteSparse_${upper}_LIBRARY NAMES ${libname})
  if(SuiteSparse_${upper}_LIBRARY AND SuiteSparse_INCLUDE_DIR
     AND EXISTS "${SuiteSparse_INCLUDE_DIR}/${header}")
    set(SuiteSparse_${target}_FOUND TRUE PARENT_SCOPE)
    if(NOT TARGET SuiteSparse::${target})
      add_library(SuiteSparse::${target} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${target} PROPERTIES
        IMPORTED_LOCATION "${SuiteSparse_${upper}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
      if(deps)
        set_property(TARGET SuiteSparse::${target} APPEND PROPERTY INTERFACE_LINK_LIBRARIES ${deps})
      endif()
    endif()
  else()
    set(SuiteSparse_${target}_FOUND FALSE PARENT_SCOPE)
  endif()
endfunction()

_hyperarm_ss_lib(Config  suitesparseconfig SuiteSparse_config.h "")
_hyperarm_ss_lib(AMD     amd     amd.h     "SuiteSparse::Config")
_hyperarm_ss_lib(CAMD    camd    camd.h    "SuiteSparse::Config")
_hyperarm_ss_lib(COLAMD  colamd  colamd.h  "SuiteSparse::Config")
_hyperarm_ss_lib(CCOLAMD ccolamd ccolamd.h "SuiteSparse::Config")
set(_ss_blas "")
if(TARGET LAPACK::LAPACK)
  list(APPEND _ss_blas LAPACK::LAPACK)
endif()
if(TARGET BLAS::BLAS)
  list(APPEND _ss_blas BLAS::BLAS)
endif()
_hyperarm_ss_lib(CHOLMOD cholmod cholmod.h
  "SuiteSparse::AMD;SuiteSparse::CAMD;SuiteSparse::COLAMD;SuiteSparse::CCOLAMD;SuiteSparse::Config;${_ss_blas}")
_hyperarm_ss_lib(UMFPACK umfpack umfpack.h
  "SuiteSparse::CHOLMOD;SuiteSparse::AMD;SuiteSparse::Config;${_ss_blas}")
_hyperarm_ss_lib(SPQR spqr SuiteSparseQR.hpp
  "SuiteSparse::CHOLMOD;SuiteSparse::Config;${_ss_blas}")
_hyperarm_ss_lib(BTF btf btf.h "SuiteSparse::Config")
_hyperarm_ss_lib(KLU klu klu.h "SuiteSparse::BTF;SuiteSparse::AMD;SuiteSparse::COLAMD;SuiteSparse::Config")

# Pull in the parts a requested component depends on.
set(_ss_required ${SuiteSparse_FIND_COMPONENTS})
if(NOT _ss_required)
  set(_ss_required UMFPACK CHOLMOD SPQR)
endif()
set(_ss_vars SuiteSparse_INCLUDE_DIR)
foreach(c IN LISTS _ss_required)
  set(SuiteSparse_${c}_FOUND ${SuiteSparse_${c}_FOUND})
endforeach()

find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_SUITESPARSECONFIG_LIBRARY
  HANDLE_COMPONENTS)
mark_as_advanced(SuiteSparse_INCLUDE_DIR)
if(SuiteSparse_FOUND AND NOT SuiteSparse_FIND_QUIETLY)
  message(STATUS "SuiteSparse: ${SuiteSparse_INCLUDE_DIR}")
endif()
