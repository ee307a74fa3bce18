# Every .c file here is part of suffsim_io (PNG, JPEG, TIFF, SQLite, HDF5 parts included).
# libjpeg (Debian libjpeg62-turbo-dev) and libtiff (libtiff-dev) read photographs and
# section stacks for `suffsim ch` (image.c).
pkg_check_modules(JPEG REQUIRED IMPORTED_TARGET libjpeg)
pkg_check_modules(TIFF REQUIRED IMPORTED_TARGET libtiff-4)
file(GLOB SUFFSIM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(suffsim_io STATIC ${SUFFSIM_IO_SOURCES})
target_include_directories(suffsim_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(suffsim_io PRIVATE SUFFSIM_SCHEMA_DIR_DEFAULT="${SUFFSIM_SCHEMA_DIR}")
target_link_libraries(suffsim_io PUBLIC suffsim_psd suffsim_core PkgConfig::YAML PkgConfig::SQLITE3 PkgConfig::PNG PkgConfig::JPEG PkgConfig::TIFF ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
