# suffsim_analysis: voxels and sections, labelling, C_H, fractal dimension,
# Laguerre cells (issue 5).  No file I/O here: PNG lives in io.
# The pore network (issue 17) triangulates with CGAL (header-only in 5.x; its exact
# predicates need GMP and MPFR): rtri.cc is the one C++ unit, behind an_rtri.h.
file(GLOB SUFFSIM_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(suffsim_analysis STATIC ${SUFFSIM_ANALYSIS_SOURCES} rtri.cc)
target_include_directories(suffsim_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_path(SUFFSIM_CGAL_INCLUDE CGAL/Regular_triangulation_3.h REQUIRED)
find_library(SUFFSIM_GMP_LIB gmp REQUIRED)
find_library(SUFFSIM_MPFR_LIB mpfr REQUIRED)
# CGAL's interval filters switch the rounding mode: GCC must not fold across that.
set_source_files_properties(rtri.cc PROPERTIES COMPILE_OPTIONS "-frounding-math")
target_link_libraries(suffsim_analysis PUBLIC suffsim_core m PRIVATE ${SUFFSIM_MPFR_LIB} ${SUFFSIM_GMP_LIB})
