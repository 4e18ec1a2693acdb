configure_file(version.hpp.in ${CMAKE_BINARY_DIR}/generated/core/vti/version.hpp @ONLY)
file(GLOB VTI_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(vti main.cpp ${VTI_CMD_SOURCES})
target_include_directories(vti PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(vti PRIVATE CLI11::CLI11 vti_common vti_config)
# Link every module library that exists in this build.
foreach(lib vti_geometry vti_io vti_imu vti_photometric vti_srw vti_thermal vti_matching vti_backend
            vti_frontend vti_init vti_estimator vti_sequences vti_eval vti_eval_matching vti_oracle vti_bench vti_landscape vti_map vti_calib
            vti_baselines vti_bag)
  if(TARGET ${lib})
    target_link_libraries(vti PRIVATE ${lib})
  endif()
endforeach()
# CLI11 is header-only and every cmd_*.cpp includes it: parse it once.
target_precompile_headers(vti PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <string> <vector>)
