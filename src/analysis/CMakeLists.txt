# suffsim_analysis: voxels and sections, labelling, C_H, fractal dimension,
# Laguerre cells (issue 5).  No file I/O here: PNG lives in io.
file(GLOB SUFFSIM_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(suffsim_analysis STATIC ${SUFFSIM_ANALYSIS_SOURCES})
target_include_directories(suffsim_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(suffsim_analysis PUBLIC suffsim_core m)
