# The ROS1 bag libraries from Debian's packages, found directly: the
# rosbag_storage CMake config runs python through ament, which we avoid.
set(_ros_libs rosbag_storage roscpp_serialization rostime cpp_common console_bridge class_loader)
set(MUNES_ROS_LIBRARIES "")
foreach(lib ${_ros_libs})
  find_library(MUNES_ROS_${lib} NAMES ${lib} REQUIRED)
  list(APPEND MUNES_ROS_LIBRARIES ${MUNES_ROS_${lib}})
endforeach()
find_package(Boost REQUIRED COMPONENTS filesystem)
find_path(MUNES_ROSBAG_INCLUDE rosbag/bag.h REQUIRED)
add_library(munes_ros_deps INTERFACE)
target_include_directories(munes_ros_deps SYSTEM INTERFACE
  ${MUNES_ROSBAG_INCLUDE}
  /usr/include/pluginlib /usr/include/class_loader /usr/include/rcutils
  /usr/include/rcpputils /usr/include/ament_index_cpp)
target_link_libraries(munes_ros_deps INTERFACE ${MUNES_ROS_LIBRARIES} Boost::filesystem)
