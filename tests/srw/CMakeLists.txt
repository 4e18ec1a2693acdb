vti_add_gtest(test_srw SOURCES test_srw.cpp test_flat_mask.cpp DEPS vti_srw vti_io vti_config)
vti_add_gtest(test_srw_cli SOURCES test_srw_cli.cpp DEPS vti_common nlohmann_json::nlohmann_json)
