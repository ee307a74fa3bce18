# Every .c file here is part of suffsim_io (PNG, SQLite, HDF5 parts included).
file(GLOB SUFFSIM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(suffsim_io STATIC ${SUFFSIM_IO_SOURCES})
target_include_directories(suffsim_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(suffsim_io PRIVATE SUFFSIM_SCHEMA_DIR_DEFAULT="${SUFFSIM_SCHEMA_DIR}")
target_link_libraries(suffsim_io PUBLIC suffsim_psd suffsim_core PkgConfig::YAML PkgConfig::SQLITE3 PkgConfig::PNG ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
