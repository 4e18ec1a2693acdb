# Tests of the scripts in scripts/ that are written in Python (each unittest case its own CTest test).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "python3 not found: the scripts' tests are not built")
  return()
endif()

foreach(case replaces_exactly_the_marked_blocks second_run_gives_the_same_bytes
             commit_file_names_the_commit missing_results_is_a_one_line_error
             missing_marker_is_a_one_line_error)
  add_test(NAME UpdateReadme.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_update_readme.py
                   ${PROJECT_SOURCE_DIR}/scripts/update_readme UpdateReadmeTest.test_${case})
  set_tests_properties(UpdateReadme.${case} PROPERTIES TIMEOUT 60)
endforeach()
