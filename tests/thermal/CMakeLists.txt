vti_add_gtest(test_thermal SOURCES test_thermal.cpp DEPS vti_thermal vti_io vti_config)
