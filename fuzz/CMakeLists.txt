# The fuzz targets (targets.hpp) are a library of every build, so the regression test replays past
# findings in the normal and sanitizer suites; the libFuzzer programs need -DVTI_FUZZ=ON and clang
# (scripts/fuzz configures both).
vti_add_library(vti_fuzz_targets SOURCES targets.cpp DEPS vti_io vti_config)
if(VTI_FUZZ)
  foreach(t asl kalibr tum config png exr)
    add_executable(fuzz_${t} fuzz_main.cpp)
    target_compile_definitions(fuzz_${t} PRIVATE VTI_FUZZ_TARGET="${t}")
    target_link_libraries(fuzz_${t} PRIVATE vti_fuzz_targets)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_executable(fuzz_seed_exr seed_exr.cpp)
  target_link_libraries(fuzz_seed_exr PRIVATE vti_io)
endif()
