vti_add_gtest(test_backend SOURCES test_parameter_blocks.cpp test_factors.cpp test_marginalization.cpp
  test_schur_lm.cpp
  test_options.cpp DEPS vti_backend vti_imu vti_config)
# Timing figures only; not a test.
add_executable(bench_backend bench_backend.cpp)
target_link_libraries(bench_backend PRIVATE vti_backend vti_imu)
