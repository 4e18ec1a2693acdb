# vti import-bag / export-bag. The unit cases write their bags with rosbag's C++ writer; the
# round trip and the python3-rosbag case run the vti program on a short smoke sequence.
vti_add_gtest(test_bag SOURCES test_bag_import.cpp DEPS vti_bag vti_io vti_ros_bag)

# A bag written by another tool: Debian's python3-rosbag (the system interpreter, not a
# virtualenv's). Without it the case skips.
set(VTI_ROS_PYTHON "")
find_program(VTI_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(VTI_SYSTEM_PYTHON3)
  execute_process(COMMAND ${VTI_SYSTEM_PYTHON3} -c "import rosbag, sensor_msgs.msg, nav_msgs.msg"
                  RESULT_VARIABLE vti_rosbag_py OUTPUT_QUIET ERROR_QUIET)
  if(vti_rosbag_py EQUAL 0)
    set(VTI_ROS_PYTHON ${VTI_SYSTEM_PYTHON3})
  endif()
endif()
vti_add_gtest(test_bag_roundtrip SOURCES test_bag_roundtrip.cpp DEPS vti_sequences vti_io vti_config)
target_compile_definitions(test_bag_roundtrip PRIVATE VTI_ROS_PYTHON="${VTI_ROS_PYTHON}"
  VTI_WRITE_BAG_PY="${CMAKE_CURRENT_SOURCE_DIR}/write_bag.py")
add_dependencies(test_bag_roundtrip vti)
