add_library(suffsim_core STATIC error.c log.c mem.c rng.c sha256.c stats.c time.c util.c)
target_include_directories(suffsim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${RANDOM123_INCLUDE_DIR})
# Nettle (nettle-dev) computes SHA-256 (sha256.c).
pkg_check_modules(NETTLE IMPORTED_TARGET nettle)
if(NOT NETTLE_FOUND)
  message(FATAL_ERROR "suffsim needs Nettle for SHA-256: no pkg-config module 'nettle' was "
    "found.  On Debian/Ubuntu: apt-get install nettle-dev (or run scripts/install-deps.sh), "
    "then configure again.")
endif()
target_link_libraries(suffsim_core PUBLIC m PkgConfig::NETTLE)
