cmake_minimum_required(VERSION 3.25)
project(ocio-tonemap VERSION 0.1.0 LANGUAGES CXX)

# Versions of the project and of the OCIO profile are formed in src/ocio/naming.cpp from these.
set(OCIO_TONEMAP_OCIO_PROFILE "2.1" CACHE STRING "ocio_profile_version written into the config")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(OCIO_TONEMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OCIO_TONEMAP_FUZZ "Build the libFuzzer target (clang, instruments everything with ASan/UBSan)" OFF)
if(OCIO_TONEMAP_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OCIO_TONEMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Debian bookworm's OpenColorIOConfig.cmake (under /usr/share/cmake) computes its prefix as "/"
# and exports the include path "/include", which CMake rejects; pkg-config is correct there.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO>=2.1)
add_library(OpenColorIO::OpenColorIO ALIAS PkgConfig::OCIO)
find_package(OpenImageIO CONFIG REQUIRED)
# Debian's OpenImageIO target lists /usr/include/opencv4 (OIIO was built with OpenCV) even when
# libopencv-dev is absent; we use no OpenCV headers, so keep only include paths that exist.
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
find_package(OpenEXR CONFIG REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_compile_options(-Wall -Wextra)

add_subdirectory(src)
add_subdirectory(plugin)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
