if(TARGET vti_map)
  vti_add_gtest(test_map SOURCES test_map_points.cpp test_radiometry.cpp test_map_cloud.cpp test_map_cli.cpp
    DEPS vti_map vti_io vti_sequences)
endif()
