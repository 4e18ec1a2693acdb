vti_add_gtest(test_matching SOURCES test_geometry.cpp test_async.cpp test_cpu_matcher.cpp DEPS vti_matching)
