vti_add_gtest(test_io
  SOURCES test_asl.cpp test_kalibr.cpp test_image_io.cpp test_dataset.cpp test_tum.cpp test_euroc_rectify.cpp test_png_decode.cpp
  DEPS vti_io PkgConfig::LIBDEFLATE)
# Timing figures only; not a test.
add_executable(bench_image_io bench_image_io.cpp)
target_link_libraries(bench_image_io PRIVATE vti_io)
# Past fuzz findings (scripts/fuzz), replayed through the same targets in every build.
vti_add_gtest(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp DEPS vti_fuzz_targets)
