vti_add_gtest(test_thermal SOURCES test_thermal.cpp test_column_pattern.cpp DEPS vti_thermal vti_io vti_config)
