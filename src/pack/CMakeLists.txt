file(GLOB SUFFSIM_PACK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(suffsim_pack STATIC ${SUFFSIM_PACK_SOURCES})
target_include_directories(suffsim_pack PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(suffsim_pack PUBLIC suffsim_dem suffsim_psd suffsim_core)
