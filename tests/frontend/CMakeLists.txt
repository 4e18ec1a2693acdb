vti_add_gtest(test_frontend SOURCES test_frontend.cpp DEPS vti_frontend)
