# Tests: one executable per tests/test_<module>.c; every TEST(name) in it is
# registered as its own ctest case, named <module>.<name>.
add_library(suffsim_test_harness STATIC harness.c)
target_include_directories(suffsim_test_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(suffsim_test_harness PRIVATE SUFFSIM_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# suffsim_add_test_file(<name> <source> LIBS <libs...> [LABELS <labels...>] [TIMEOUT s])
function(suffsim_add_test_file name source)
  cmake_parse_arguments(T "" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE suffsim_test_harness ${T_LIBS})
  target_compile_definitions(${name} PRIVATE SUFFSIM_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             SUFFSIM_BINARY="$<TARGET_FILE:suffsim>")
  add_dependencies(${name} suffsim)
  # Re-configure when the file changes, so that new TEST cases get registered.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  file(STRINGS ${source} lines REGEX "^TEST\\(([A-Za-z0-9_]+)\\)")
  string(REGEX REPLACE "^test_" "" mod ${name})
  foreach(line ${lines})
    string(REGEX REPLACE "^TEST\\(([A-Za-z0-9_]+)\\).*" "\\1" tname "${line}")
    add_test(NAME ${mod}.${tname} COMMAND ${name} ${tname})
    set_tests_properties(${mod}.${tname} PROPERTIES
      ENVIRONMENT "SUFFSIM_SOURCE_DIR=${CMAKE_SOURCE_DIR};SUFFSIM_BINARY=$<TARGET_FILE:suffsim>")
    if(T_LABELS)
      set_tests_properties(${mod}.${tname} PROPERTIES LABELS "${T_LABELS}")
    endif()
    if(T_TIMEOUT)
      set_tests_properties(${mod}.${tname} PROPERTIES TIMEOUT ${T_TIMEOUT})
    endif()
  endforeach()
endfunction()

# Shell-script tests (CLI end to end): tests/cli/*.sh, each one ctest case.
function(suffsim_add_script_test name script)
  cmake_parse_arguments(T "" "TIMEOUT" "LABELS" ${ARGN})
  add_test(NAME ${name} COMMAND bash ${script})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "SUFFSIM_SOURCE_DIR=${CMAKE_SOURCE_DIR};SUFFSIM_BINARY=$<TARGET_FILE:suffsim>")
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
  if(T_TIMEOUT)
    set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT})
  endif()
endfunction()


foreach(mod core psd io dem analysis pack sched cli fuzz extremes report faults)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()
