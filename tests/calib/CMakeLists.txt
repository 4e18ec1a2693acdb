if(TARGET vti_calib)
  vti_add_gtest(test_calib SOURCES test_calib_bias.cpp test_calib_sequence.cpp test_calib_e2e.cpp test_calib_adjust.cpp
    DEPS vti_calib vti_sequences vti_io)
endif()
