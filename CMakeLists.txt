cmake_minimum_required(VERSION 3.20)
project(vti_harness VERSION 0.1.0 LANGUAGES CXX)

# Release (-O3) by default: benchmarks need the optimised inner loops, and without debug info
# the Eigen/Ceres-heavy files compile in half the time. RelWithDebInfo (also -O3) to debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(VTI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VTI_TSAN "Build with ThreadSanitizer (scripts/test --tsan)" OFF)
option(VTI_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz)" OFF)
option(VTI_BUILD_TESTS "Build the GoogleTest suite" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# RelWithDebInfo defaults to -O2; the photometric inner loops want -O3.
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
if(VTI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VTI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VTI_FUZZ needs clang (CXX=clang++); scripts/fuzz configures it")
  endif()
  # Coverage for libFuzzer plus ASan/UBSan in every library; a UB report stops the fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_compile_definitions(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)  # the libFuzzer convention
  add_link_options(-fsanitize=address,undefined)
endif()
if(VTI_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video)
find_package(Ceres REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)

include(cmake/vti_helpers.cmake)

add_subdirectory(core)
add_subdirectory(sequences)
add_subdirectory(eval)
add_subdirectory(baselines_adapters)
add_subdirectory(core/vti)  # the single CLI program links every module, so it comes last
add_subdirectory(fuzz)

if(VTI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
