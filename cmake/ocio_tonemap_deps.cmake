# Workarounds for Debian bookworm's CMake files of OpenColorIO and OpenImageIO, shared by this
# project's CMakeLists.txt and the installed package config (ocio_tonemapConfig.cmake), so that
# a consumer of the installed package needs neither.

# OpenColorIO::OpenColorIO. Debian bookworm's OpenColorIOConfig.cmake (under /usr/share/cmake)
# computes its prefix as "/" and exports the include path "/include", which CMake rejects;
# pkg-config is correct there. Defines the target from OpenColorIO.pc when pkg-config finds
# it; otherwise leaves it to find_package(OpenColorIO CONFIG) (a correct upstream install).
function(otm_import_opencolorio)
  if(TARGET OpenColorIO::OpenColorIO)
    return()
  endif()
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(OTM_OCIO QUIET IMPORTED_TARGET OpenColorIO>=2.1)
  endif()
  if(TARGET PkgConfig::OTM_OCIO)
    add_library(OpenColorIO::OpenColorIO INTERFACE IMPORTED)
    set_target_properties(OpenColorIO::OpenColorIO PROPERTIES INTERFACE_LINK_LIBRARIES PkgConfig::OTM_OCIO)
  endif()
endfunction()

# Debian's OpenImageIO targets list /usr/include/opencv4 (OIIO was built with OpenCV) even when
# libopencv-dev is absent; nothing of ours includes OpenCV headers, so keep only include paths
# that exist.
function(otm_fix_openimageio_includes)
  foreach(tgt OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
    if(TARGET ${tgt})
      get_target_property(_incs ${tgt} INTERFACE_INCLUDE_DIRECTORIES)
      if(_incs)
        set(_keep "")
        foreach(d IN LISTS _incs)
          if(EXISTS "${d}" OR d MATCHES "^\\$<")
            list(APPEND _keep "${d}")
          endif()
        endforeach()
        set_target_properties(${tgt} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_keep}")
      endif()
    endif()
  endforeach()
endfunction()
