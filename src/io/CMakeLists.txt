# Every .c file here is part of suffsim_io (PNG, JPEG, TIFF, SQLite, HDF5 parts included).
# libjpeg (Debian libjpeg62-turbo-dev) and libtiff (libtiff-dev) read photographs and
# section stacks for `suffsim ch` (image.c); libarchive (libarchive-dev) writes and reads the
# study archives (archive.c).
# Missing, they stop the configuration with the Debian package to install.
pkg_check_modules(JPEG IMPORTED_TARGET libjpeg)
if(NOT JPEG_FOUND)
  message(FATAL_ERROR "suffsim needs libjpeg (libjpeg-turbo) to read JPEG photographs: no "
    "pkg-config module 'libjpeg' was found.  On Debian/Ubuntu: apt-get install "
    "libjpeg62-turbo-dev (or run scripts/install-deps.sh), then configure again.")
endif()
pkg_check_modules(TIFF IMPORTED_TARGET libtiff-4)
if(NOT TIFF_FOUND)
  message(FATAL_ERROR "suffsim needs libtiff to read TIFF images and section stacks: no "
    "pkg-config module 'libtiff-4' was found.  On Debian/Ubuntu: apt-get install libtiff-dev "
    "(or run scripts/install-deps.sh), then configure again.")
endif()
pkg_check_modules(ARCHIVE IMPORTED_TARGET libarchive)
if(NOT ARCHIVE_FOUND)
  message(FATAL_ERROR "suffsim needs libarchive to write and read study archives: no "
    "pkg-config module 'libarchive' was found.  On Debian/Ubuntu: apt-get install "
    "libarchive-dev (or run scripts/install-deps.sh), then configure again.")
endif()
file(GLOB SUFFSIM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(suffsim_io STATIC ${SUFFSIM_IO_SOURCES})
target_include_directories(suffsim_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(suffsim_io PRIVATE SUFFSIM_SCHEMA_DIR_DEFAULT="${SUFFSIM_SCHEMA_DIR}")
target_link_libraries(suffsim_io PUBLIC suffsim_psd suffsim_core PkgConfig::YAML PkgConfig::SQLITE3 PkgConfig::PNG PkgConfig::JPEG PkgConfig::TIFF PkgConfig::ARCHIVE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
