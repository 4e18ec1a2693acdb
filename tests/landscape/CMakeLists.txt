if(TARGET vti_landscape)
  vti_add_gtest(test_landscape SOURCES test_landscape.cpp DEPS vti_landscape vti_config)
endif()
