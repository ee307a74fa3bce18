# The run engine: plans, the scheduler, the job-type registry.
file(GLOB SUFFSIM_SCHED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(suffsim_sched STATIC ${SUFFSIM_SCHED_SOURCES})
add_dependencies(suffsim_sched suffsim_version_header)
target_include_directories(suffsim_sched PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(suffsim_sched PUBLIC suffsim_pack suffsim_analysis suffsim_dem suffsim_io suffsim_psd suffsim_core m)
# Study archives (src/io/archive.c) are gzip-compressed: zlib is linked here,
# into suffsim_io's interface, so the top-level CMakeLists stays as it is.
find_package(ZLIB REQUIRED)
target_link_libraries(suffsim_io PUBLIC ZLIB::ZLIB)
# The compiler and flags recorded in study archives' manifests.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _sched_bt)
target_compile_definitions(suffsim_sched PRIVATE
  SUFFSIM_C_COMPILER="${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION}"
  SUFFSIM_C_FLAGS="${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${_sched_bt}}")
