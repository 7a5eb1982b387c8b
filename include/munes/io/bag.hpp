#pragma once
// ROS1 bag reading and writing behind plain munes types. The implementation
// (src/io/rosbag/) is compiled as C++17 against Debian's rosbag_storage; no
// ROS type appears here. Errors on bad files are munes::InputError.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::io {

struct BagTopicInfo {
  std::string topic;
  std::string type;
  std::uint64_t count = 0;
  double first_stamp = 0;  ///< bag receive time of the first message [s]
  double last_stamp = 0;
  double rate_hz() const {
    return count > 1 && last_stamp > first_stamp ? (count - 1) / (last_stamp - first_stamp) : 0.0;
  }
};

struct BagInfo {
  std::string path;
  std::uint64_t size_bytes = 0;
  std::uint64_t messages = 0;
  double start = 0;
  double end = 0;
  std::vector<BagTopicInfo> topics;
  double duration() const { return end - start; }
};

/// Topics, types, counts and time span, like `rosbag info`. Throws InputError
/// for a missing, unreadable or truncated file.
BagInfo read_bag_info(const std::string& path);

/// Writes a bag atomically: messages go to `<path>.part`, renamed to `path`
/// by close(). A writer destroyed without close() removes the partial file,
/// so a failed run never leaves a bag that looks whole.
class BagWriter {
 public:
  explicit BagWriter(const std::string& path);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// sensor_msgs/PointCloud2 in the Velodyne driver's layout: x y z intensity
  /// (float32), ring (uint16), time (float32), point_step 22.
  void write_scan(const std::string& topic, const Scan& scan);
  /// sensor_msgs/FluidPressure, fluid_pressure in Pa.
  void write_pressure(const std::string& topic, const PressureSample& sample,
                      const std::string& frame_id = "barometer");
  /// nav_msgs/Path of the given poses (frame `map`), stamped `stamp`.
  void write_path(const std::string& topic, double stamp, const std::vector<StampedPose>& poses);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct BagReadOptions {
  std::string scan_topic = "/velodyne_points";
  std::string pressure_topic = "/pressure";
};

/// Notes on a bag's content worth telling the user once (a missing ring or
/// time field, skipped messages).
struct BagReadReport {
  std::uint64_t scans = 0;
  std::uint64_t pressure_samples = 0;
  std::uint64_t skipped_messages = 0;
  std::vector<std::string> warnings;
};

/// Streams scans and pressure samples in bag time order. A PointCloud2 needs
/// float x y z; intensity, ring and time are taken when present (any numeric
/// type; `t`, `timestamp` or `time_stamp` are accepted for time, `channel`
/// for ring) and flagged absent in Scan otherwise. Null callbacks skip that
/// topic.
BagReadReport read_bag(const std::string& path, const BagReadOptions& options,
                       const std::function<void(const Scan&)>& on_scan,
                       const std::function<void(const PressureSample&)>& on_pressure);

}  // namespace munes::io
