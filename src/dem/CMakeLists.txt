# The DEM engine (issue 4): one library, public header dem.h.
file(GLOB SUFFSIM_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(suffsim_dem STATIC ${SUFFSIM_DEM_SOURCES})
target_include_directories(suffsim_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(suffsim_dem PUBLIC suffsim_core m)
if(OpenMP_C_FOUND)
  target_link_libraries(suffsim_dem PUBLIC OpenMP::OpenMP_C)
endif()

# The benchmark driver of bench/dem-vs-liggghts (not installed).
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/dem/bench_dem.c)
  add_executable(suffsim_dem_bench ${CMAKE_SOURCE_DIR}/bench/dem/bench_dem.c)
  target_link_libraries(suffsim_dem_bench PRIVATE suffsim_dem suffsim_core)
endif()
