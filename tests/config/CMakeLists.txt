vti_add_gtest(test_config SOURCES test_config.cpp DEPS vti_config)
