add_library(suffsim_core STATIC error.c log.c mem.c rng.c sha256.c stats.c time.c util.c)
target_include_directories(suffsim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${RANDOM123_INCLUDE_DIR})
target_link_libraries(suffsim_core PUBLIC m)
