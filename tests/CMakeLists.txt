# Shared test helpers: numeric Jacobians, paths to ../shared/data.
add_library(vti_testing STATIC support/test_support.cpp)
target_include_directories(vti_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vti_testing PUBLIC vti_common Eigen3::Eigen GTest::gtest)
# Paths are defined for one file only: the other test objects stay valid when the checkout moves.
set_source_files_properties(support/test_support.cpp PROPERTIES
  COMPILE_DEFINITIONS VTI_BINARY_DIR="${CMAKE_BINARY_DIR}")

# One folder per module; each holds its own CMakeLists.txt.
file(GLOB VTI_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${VTI_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
