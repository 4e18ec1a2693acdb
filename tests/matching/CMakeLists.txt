vti_add_gtest(test_matching SOURCES test_geometry.cpp test_async.cpp test_cpu_matcher.cpp test_match_diagnostics.cpp test_sensor_gates.cpp DEPS vti_matching)
# Geometry of the evaluation on a tiny generated sequence (links the generator).
vti_add_gtest(test_matching_gt SOURCES test_ground_truth.cpp DEPS vti_matching vti_sequences vti_io)
