add_library(suffsim_io STATIC yaml.c json.c schema.c soil.c)
target_include_directories(suffsim_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(suffsim_io PRIVATE SUFFSIM_SCHEMA_DIR_DEFAULT="${SUFFSIM_SCHEMA_DIR}")
target_link_libraries(suffsim_io PUBLIC suffsim_psd suffsim_core PkgConfig::YAML)
