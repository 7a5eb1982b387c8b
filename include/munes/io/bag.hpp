#pragma once
// ROS1 bag reading and writing behind plain munes types. Reading is our own
// checked reader of the bag format (bag_file.hpp); writing (src/io/rosbag/)
// is compiled as C++17 against Debian's rosbag_storage; no ROS type appears
// here. Errors on bad files are munes::InputError.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "munes/core/types.hpp"
#include "munes/io/map_folder.hpp"
#include "munes/io/recording.hpp"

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
  StorageInfo storage;
  std::string damage;  ///< what was damaged and skipped, empty for a sound bag
  double duration() const { return end - start; }
};

/// Topics, types, counts and time span, like `rosbag info`, of a ROS1 bag or
/// an MCAP file. Throws InputError for a missing or unreadable file or one
/// that is neither; a damaged or cut file gives what is readable and says
/// what was not.
BagInfo read_bag_info(const std::string& path);

/// A solid shown in RViz: a box or an upright cylinder, with a label.
struct Marker {
  std::string ns;  ///< group, e.g. "elevators"
  int id = 0;
  bool cylinder = false;
  double x = 0, y = 0, z = 0;                 ///< centre [m]
  double size_x = 1, size_y = 1, size_z = 1;  ///< extent [m]
  double yaw_rad = 0;
  float r = 1, g = 1, b = 1, a = 0.5f;
};

/// How a writer compresses its chunks (rosbag record's --bz2 and --lz4;
/// MCAP's lz4 and zstd). Bz2 is ROS1's only, Zstd MCAP's only.
enum class BagCompression { None, Bz2, Lz4, Zstd };

/// Writes a bag atomically: messages go to `<path>.part`, renamed to `path`
/// by close(). A writer destroyed without close() removes the partial file,
/// so a failed run never leaves a bag that looks whole. A path ending in
/// `.mcap` is written as MCAP with ROS 2 (CDR) messages, profile `ros2`,
/// for ros2 bag, RViz2 and Foxglove; any other as a ROS1 bag.
/// A path BagWriter writes as MCAP: one ending in `.mcap`.
bool is_mcap_path(const std::string& path);

class BagWriter {
 public:
  explicit BagWriter(const std::string& path, BagCompression compression = BagCompression::None);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// sensor_msgs/PointCloud2 in the Velodyne driver's layout: x y z intensity
  /// (float32), ring (uint16), time (float32), point_step 22.
  void write_scan(const std::string& topic, const Scan& scan);
  /// The same received at `receive_stamp` (the bag's time of the message),
  /// which may differ from the header's stamp, as a recorder's does.
  void write_scan(const std::string& topic, const Scan& scan, double receive_stamp);
  /// sensor_msgs/FluidPressure, fluid_pressure in Pa.
  void write_pressure(const std::string& topic, const PressureSample& sample,
                      const std::string& frame_id = "barometer");
  /// The same received at `receive_stamp` (see write_scan).
  void write_pressure(const std::string& topic, const PressureSample& sample, double receive_stamp);
  /// nav_msgs/Path of the given poses (frame `map`), stamped `stamp`.
  /// `latched`: the connection is marked latched, as a latched publisher's
  /// is, so `rosbag play` hands it to subscribers that join late (RViz).
  void write_path(const std::string& topic, double stamp, const std::vector<StampedPose>& poses,
                  bool latched = false);
  /// sensor_msgs/PointCloud2 of map points in frame `map`: x y z intensity
  /// (float32), ring (uint16), floor (int32), point_step 20.
  void write_map_cloud(const std::string& topic, double stamp, const std::vector<MapPoint>& points,
                       bool latched);
  /// geometry_msgs/PoseStamped in frame `map`.
  void write_pose(const std::string& topic, const StampedPose& pose);
  /// std_msgs/Int32.
  void write_int(const std::string& topic, double stamp, int value);
  /// std_msgs/String.
  void write_text(const std::string& topic, double stamp, const std::string& text,
                  bool latched = false);
  /// visualization_msgs/MarkerArray of boxes and cylinders in frame `map`.
  void write_markers(const std::string& topic, double stamp, const std::vector<Marker>& markers,
                     bool latched);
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

/// Streams scans and pressure samples in the recorder's time order, from a
/// ROS1 bag or an MCAP file (ROS1 or CDR messages); a scan or sample is
/// stamped by its header (the recorder's time where that is unset). A PointCloud2 needs
/// float x y z; intensity, ring and time are taken when present (any numeric
/// type; `t`, `timestamp` or `time_stamp` are accepted for time, `channel`
/// for ring) and flagged absent in Scan otherwise. Null callbacks skip that
/// topic.
BagReadReport read_bag(const std::string& path, const BagReadOptions& options,
                       const std::function<void(const Scan&)>& on_scan,
                       const std::function<void(const PressureSample&)>& on_pressure);

}  // namespace munes::io
