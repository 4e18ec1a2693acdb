# ROS1 bags through Debian's rosbag_storage (librosbag-storage-dev). The ROS headers stay private
# to this library: its own headers name no ROS type, so no other target sees them.
find_path(VTI_ROSBAG_INCLUDE rosbag/bag.h)
find_path(VTI_SENSOR_MSGS_INCLUDE sensor_msgs/Image.h)
find_path(VTI_NAV_MSGS_INCLUDE nav_msgs/Odometry.h)
# rosbag/bag.h includes the ROS 2 pluginlib that Debian builds it against; its headers and those
# of its dependencies sit one folder deeper than /usr/include.
find_path(VTI_PLUGINLIB_INCLUDE pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(VTI_CLASS_LOADER_INCLUDE class_loader/multi_library_class_loader.hpp PATH_SUFFIXES class_loader)
find_path(VTI_RCUTILS_INCLUDE rcutils/logging_macros.h PATH_SUFFIXES rcutils)
find_path(VTI_RCPPUTILS_INCLUDE rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(VTI_AMENT_INDEX_INCLUDE ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
set(vti_ros_libs)
foreach(lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge boost_filesystem)
  find_library(VTI_LIB_${lib} ${lib})
  if(NOT VTI_LIB_${lib})
    message(FATAL_ERROR "lib${lib} not found: run scripts/setup (librosbag-storage-dev, libsensor-msgs-dev, libnav-msgs-dev)")
  endif()
  list(APPEND vti_ros_libs ${VTI_LIB_${lib}})
endforeach()
foreach(var VTI_ROSBAG_INCLUDE VTI_SENSOR_MSGS_INCLUDE VTI_NAV_MSGS_INCLUDE VTI_PLUGINLIB_INCLUDE VTI_CLASS_LOADER_INCLUDE
            VTI_RCUTILS_INCLUDE VTI_RCPPUTILS_INCLUDE VTI_AMENT_INDEX_INCLUDE)
  if(NOT ${var})
    message(FATAL_ERROR "${var}: ROS bag headers not found: run scripts/setup")
  endif()
endforeach()

# The ROS side as one interface target, for this library and the tests that write bags themselves.
add_library(vti_ros_bag INTERFACE)
target_include_directories(vti_ros_bag SYSTEM INTERFACE ${VTI_PLUGINLIB_INCLUDE} ${VTI_CLASS_LOADER_INCLUDE}
  ${VTI_RCUTILS_INCLUDE} ${VTI_RCPPUTILS_INCLUDE} ${VTI_AMENT_INDEX_INCLUDE})
target_link_libraries(vti_ros_bag INTERFACE ${vti_ros_libs})

file(GLOB VTI_BAG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vti_add_library(vti_bag SOURCES ${VTI_BAG_SOURCES} DEPS vti_common vti_config vti_io)
target_link_libraries(vti_bag PRIVATE vti_ros_bag)
