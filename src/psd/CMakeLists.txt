add_library(suffsim_psd STATIC psd.c criteria.c)
target_include_directories(suffsim_psd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(suffsim_psd PUBLIC suffsim_core)
