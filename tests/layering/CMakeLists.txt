# Layering: nothing under core/ but the program (core/vti) includes eval/, sequences/ or
# baselines_adapters/. The fixture holds one core file that breaks the rule: the check must fail on it.
add_test(NAME layering.core_includes_no_upper_layer
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_includes.cmake)
add_test(NAME layering.check_rejects_a_core_file_including_eval
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixture -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_includes.cmake)
set_tests_properties(layering.check_rejects_a_core_file_including_eval PROPERTIES WILL_FAIL TRUE)
