# suffsim: YAML job files -> reproducible granular-packing studies.
# One static library per module of src/, one binary `suffsim`, tests under CTest.
cmake_minimum_required(VERSION 3.25)
# C throughout; C++ for the one unit that wraps CGAL (src/analysis/rtri.cc).
project(suffsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings are errors in CI (CI=true in the environment) or when asked for.
if(DEFINED ENV{CI} AND "$ENV{CI}" STREQUAL "true")
  set(_werror_default ON)
else()
  set(_werror_default OFF)
endif()
option(SUFFSIM_WERROR "Treat compiler warnings as errors" ${_werror_default})
option(SUFFSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Truncation of messages into fixed buffers is deliberate (bounded error records).
add_compile_options(-Wall -Wextra -Wshadow $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes> -Wno-unused-parameter -Wno-format-truncation)
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
if(SUFFSIM_WERROR)
  add_compile_options(-Werror)
endif()
option(SUFFSIM_FUZZ "Build libFuzzer targets (needs clang); instruments every library" OFF)
if(SUFFSIM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SUFFSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP COMPONENTS C)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# Version and git commit baked in at build time (re-read on every build).
add_custom_target(suffsim_version_header ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/suffsim_version.h
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/suffsim_version.h
  COMMENT "Recording suffsim version and git commit")

# Schemas are read at run time from the source tree (single source of truth);
# the installed copy is found next to the binary's share directory.
set(SUFFSIM_SCHEMA_DIR "${CMAKE_SOURCE_DIR}/schemas")

add_subdirectory(src/core)
add_subdirectory(src/psd)
add_subdirectory(src/io)
foreach(mod dem analysis pack report sched)
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/${mod}/CMakeLists.txt)
    add_subdirectory(src/${mod})
  endif()
endforeach()
add_subdirectory(src/cli)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
