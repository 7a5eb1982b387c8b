#pragma once
// The ROS 2 messages munes writes, serialised as CDR, with their `ros2msg`
// schemas as rosbag2 stores them (the type's definition, then each type it
// uses after a line of '=' and "MSG: package/Type"). Layouts are Humble's.
#include <cstdint>
#include <string>
#include <vector>

#include "munes/core/types.hpp"
#include "munes/io/bag.hpp"

namespace munes::io::ros2 {

struct MessageType {
  const char* name;  ///< e.g. sensor_msgs/msg/PointCloud2
  std::string definition;
};

const MessageType& point_cloud2_type();
const MessageType& fluid_pressure_type();
const MessageType& pose_stamped_type();
const MessageType& path_type();
const MessageType& int32_type();
const MessageType& string_type();
const MessageType& marker_array_type();

std::vector<std::uint8_t> point_cloud2(double stamp, const std::string& frame, std::uint32_t width,
                                       const std::vector<PointFieldView>& fields,
                                       const std::vector<std::uint8_t>& data);
std::vector<std::uint8_t> fluid_pressure(const PressureSample& s, const std::string& frame);
std::vector<std::uint8_t> pose_stamped(const StampedPose& p, const std::string& frame);
std::vector<std::uint8_t> path(double stamp, const std::vector<StampedPose>& poses,
                               const std::string& frame);
std::vector<std::uint8_t> int32(int value);
std::vector<std::uint8_t> string(const std::string& text);
std::vector<std::uint8_t> marker_array(double stamp, const std::vector<Marker>& markers,
                                       const std::string& frame);

}  // namespace munes::io::ros2
