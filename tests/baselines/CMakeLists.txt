set(VTI_BASELINES_TEST_DEPS vti_baselines vti_io yaml-cpp ${OpenCV_LIBS})
set(VTI_BASELINES_TEST_DEFS "")
if(TARGET vti_eval)
  list(APPEND VTI_BASELINES_TEST_DEPS vti_eval)
  set(VTI_BASELINES_TEST_DEFS VTI_HAVE_EVAL)
endif()
vti_add_gtest(test_baselines
  SOURCES test_import.cpp test_export.cpp test_run.cpp synthetic_sequence.cpp
  DEPS ${VTI_BASELINES_TEST_DEPS} TIMEOUT 120)
target_compile_definitions(test_baselines PRIVATE ${VTI_BASELINES_TEST_DEFS})
