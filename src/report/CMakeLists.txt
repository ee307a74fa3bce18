# suffsim_report: `suffsim report`, a study of the results database as an
# HTML page with SVG charts (report.h).  It reads the database only and sits
# beside the run engine, not in it: cli -> report -> pack, analysis, io, psd,
# core; the sections are listed in sections.h, one file each.
file(GLOB SUFFSIM_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(suffsim_report STATIC ${SUFFSIM_REPORT_SOURCES})
add_dependencies(suffsim_report suffsim_version_header)
target_include_directories(suffsim_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(suffsim_report PUBLIC suffsim_pack suffsim_analysis suffsim_io suffsim_psd suffsim_core m)
