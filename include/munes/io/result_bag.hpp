#pragma once
// A map folder as a bag to replay in RViz beside the recording (a ROS1 bag,
// or MCAP of ROS 2 messages for RViz2 and Foxglove when the name ends in
// `.mcap`): every message in frame `map`, stamped in the recording's time.
//
//   /munes/map          sensor_msgs/PointCloud2, latched: the map (x y z intensity ring floor)
//   /munes/path         nav_msgs/Path, latched: the optimised trajectory, every scan
//   /munes/pose         geometry_msgs/PoseStamped at each scan: the sensor pose
//   /munes/floor        std_msgs/Int32: the floor label, at each change and once a second
//   /munes/transitions  std_msgs/String at each transition's start: its JSON record
//   /munes/objects      visualization_msgs/MarkerArray, latched: elevator shafts and stairs
#include <string>

#include "munes/io/map_folder.hpp"

namespace munes::io {

/// Writes atomically (bag.hpp's BagWriter); InputError when the folder has no trajectory.
void write_result_bag(const std::string& path, const MapFolder& map);

}  // namespace munes::io
