vti_add_gtest(test_frontend SOURCES test_frontend.cpp test_immature_point.cpp DEPS vti_frontend)
