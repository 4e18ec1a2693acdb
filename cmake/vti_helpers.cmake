# vti_add_library(<name> SOURCES ... DEPS ...)
# One static library per module; include paths are rooted at the repository so that
# headers are included as "core/geometry/se3.hpp".
function(vti_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

# vti_add_gtest(<name> SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s] [RUN_SERIAL])
# Each GoogleTest case becomes its own CTest test, so the CTest summary counts real cases.
function(vti_add_gtest name)
  cmake_parse_arguments(ARG "RUN_SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  set(serial FALSE)
  if(ARG_RUN_SERIAL)
    set(serial TRUE)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} vti_testing GTest::gtest GTest::gtest_main)
  set(props TIMEOUT ${ARG_TIMEOUT} RUN_SERIAL ${serial})
  # The program's name is a label too: `ctest -L '^test_io$'` runs one program's cases (the
  # sanitizer runs of scripts/test build only some programs).
  list(APPEND props LABELS "${ARG_LABELS};${name}")
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60
    PROPERTIES ${props})
endfunction()
