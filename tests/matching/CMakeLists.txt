vti_add_gtest(test_matching SOURCES test_geometry.cpp test_async.cpp test_cpu_matcher.cpp test_match_diagnostics.cpp test_sensor_gates.cpp
  DEPS vti_matching vti_eval_matching)
# Geometry of the evaluation on a tiny generated sequence (links the generator).
vti_add_gtest(test_matching_gt SOURCES test_ground_truth.cpp DEPS vti_matching vti_eval_matching vti_sequences vti_io)

# The matcher's figures (LLVIP accuracy, one-core latency, candidates against the GT): a
# benchmark beside the module's tests, built into build/bin, asserting nothing.
add_executable(bench_matcher bench_matcher.cpp bench_support.cpp bench_gates.cpp)
target_link_libraries(bench_matcher PRIVATE vti_matching vti_eval_matching CLI11::CLI11)
