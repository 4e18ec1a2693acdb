vti_add_gtest(test_common SOURCES test_time.cpp test_latency.cpp DEPS vti_common)
