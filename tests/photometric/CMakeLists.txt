vti_add_gtest(test_photometric SOURCES test_photometric_cost.cpp test_image_ops.cpp test_pose_pair_solve.cpp
  DEPS vti_photometric vti_backend vti_io)
# Timing figures only; not a test.
add_executable(bench_photometric bench_photometric.cpp)
target_link_libraries(bench_photometric PRIVATE vti_photometric vti_backend Ceres::ceres)
