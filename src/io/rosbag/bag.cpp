// ROS1 bag writer, compiled as C++17 (ROS1 message headers are not C++20).
// Reading is ROS-free and checked: bag_file.hpp, bag_reader.cpp.
#include "munes/io/bag.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Path.h>
#include <rosbag/bag.h>
#include <sensor_msgs/FluidPressure.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>
#include <std_msgs/Int32.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

#include "../ros2_messages.hpp"
#include "munes/core/error.hpp"
#include "munes/core/version.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/input_file.hpp"
#include "munes/io/mcap_writer.hpp"
#include "munes/io/point_cloud2.hpp"

namespace munes::io {
namespace fs = std::filesystem;

namespace {

ros::Time to_ros(double stamp) {
  if (!(stamp >= 0) || !std::isfinite(stamp)) stamp = 0;
  const double sec = std::floor(stamp);
  auto nsec = static_cast<std::uint32_t>(std::llround((stamp - sec) * 1e9));
  auto s = static_cast<std::uint32_t>(sec);
  if (nsec >= 1000000000u) {
    nsec -= 1000000000u;
    ++s;
  }
  return ros::Time(s, nsec);
}

}  // namespace

// ------------------------------------------------------------------ writer

namespace {

std::uint64_t to_ns(double stamp) {
  return stamp > 0 && std::isfinite(stamp) ? static_cast<std::uint64_t>(std::llround(stamp * 1e9))
                                           : 0;
}

// What `ros2 bag record` stores of a publisher's QoS: reliable, and
// transient-local for a latched topic, so RViz2 joining late gets it.
std::string offered_qos(bool latched) {
  const char* forever = "\n    sec: 2147483647\n    nsec: 4294967295";
  return std::string("- history: 3\n  depth: 0\n  reliability: 1\n  durability: ") +
         (latched ? "1" : "2") + "\n  deadline:" + forever + "\n  lifespan:" + forever +
         "\n  liveliness: 1\n  liveliness_lease_duration:" + forever +
         "\n  avoid_ros_namespace_conventions: false";
}

// ROS 2 messages into an MCAP file, one channel per topic.
struct Ros2Output {
  McapWriter mcap;
  Ros2Output(const std::string& path, BagCompression compression)
      : mcap(path, {compression == BagCompression::Lz4    ? McapCompression::kLz4
                    : compression == BagCompression::None ? McapCompression::kNone
                                                          : McapCompression::kZstd,
                    4u << 20, "ros2", std::string("munes ") + kVersion}) {}
  void write(const std::string& topic, const ros2::MessageType& type, double stamp,
             const std::vector<std::uint8_t>& data, bool latched = false) {
    const std::uint16_t schema = mcap.add_schema(type.name, "ros2msg", type.definition);
    const std::uint16_t channel =
        mcap.add_channel(topic, schema, "cdr", {{"offered_qos_profiles", offered_qos(latched)}});
    mcap.write(channel, to_ns(stamp), to_ns(stamp), data);
  }
};

}  // namespace

struct BagWriter::Impl {
  std::string path;
  std::string part;
  rosbag::Bag bag;
  std::unique_ptr<Ros2Output> ros2;  ///< set when writing MCAP
  bool open = false;
  std::uint32_t scan_seq = 0;
  std::uint32_t pressure_seq = 0;
};

BagWriter::BagWriter(const std::string& path, BagCompression compression)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->part = path + ".part";
  if (is_mcap_path(path)) {
    if (compression == BagCompression::Bz2)
      throw InputError("bag '" + path + "': MCAP has no bz2 compression (lz4 or zstd)");
    impl_->ros2 = std::make_unique<Ros2Output>(path, compression);
    return;
  }
  if (compression == BagCompression::Zstd)
    throw InputError("bag '" + path + "': a ROS1 bag has no zstd compression (bz2 or lz4)");
  check_output_file(path, {}, "bag");
  try {
    impl_->bag.open(impl_->part, rosbag::bagmode::Write);
    impl_->bag.setCompression(compression == BagCompression::Bz2 ? rosbag::compression::BZ2
                              : compression == BagCompression::Lz4
                                  ? rosbag::compression::LZ4
                                  : rosbag::compression::Uncompressed);
  } catch (const std::exception& e) {
    throw InputError("cannot write bag '" + path + "': " + e.what());
  }
  impl_->open = true;
}

BagWriter::~BagWriter() {
  if (impl_ && impl_->open) {
    try {
      impl_->bag.close();
    } catch (...) {
    }
    std::error_code ec;
    fs::remove(impl_->part, ec);
  }
}

namespace {

// The connection header a latched publisher sends. A header given to
// Bag::write replaces the one it would write, so it carries the type too.
template <typename Message>
boost::shared_ptr<ros::M_string> latched_header() {
  auto h = boost::make_shared<ros::M_string>();
  (*h)["type"] = ros::message_traits::datatype<Message>();
  (*h)["md5sum"] = ros::message_traits::md5sum<Message>();
  (*h)["message_definition"] = ros::message_traits::definition<Message>();
  (*h)["latching"] = "1";
  (*h)["callerid"] = "/munes";
  return h;
}

geometry_msgs::Pose to_pose(const StampedPose& p) {
  geometry_msgs::Pose out;
  out.position.x = p.position.x();
  out.position.y = p.position.y();
  out.position.z = p.position.z();
  out.orientation.x = p.orientation.x();
  out.orientation.y = p.orientation.y();
  out.orientation.z = p.orientation.z();
  out.orientation.w = p.orientation.w();
  return out;
}

// An unorganised cloud in the layout munes writes (point_cloud2.hpp).
sensor_msgs::PointCloud2 cloud_message(double stamp, const std::string& frame, std::size_t n,
                                       const char* last_field, std::uint8_t last_type,
                                       std::vector<std::uint8_t> data) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = to_ros(stamp);
  msg.header.frame_id = frame;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(n);
  for (const PointFieldView& v : written_fields(last_field, last_type)) {
    sensor_msgs::PointField f;
    f.name = v.name;
    f.offset = v.offset;
    f.datatype = v.datatype;
    f.count = v.count;
    msg.fields.push_back(f);
  }
  msg.is_bigendian = false;
  msg.point_step = kWrittenPointStep;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data = std::move(data);
  return msg;
}

}  // namespace

void BagWriter::write_scan(const std::string& topic, const Scan& scan) {
  write_scan(topic, scan, scan.stamp);
}

void BagWriter::write_scan(const std::string& topic, const Scan& scan, double receive_stamp) {
  if (impl_->ros2)
    return impl_->ros2->write(topic, ros2::point_cloud2_type(), receive_stamp,
                              ros2::point_cloud2(scan.stamp, scan.frame_id,
                                                 static_cast<std::uint32_t>(scan.points.size()),
                                                 written_fields("time", 7),
                                                 pack_points(scan.points, &PointXYZIRT::time)));
  sensor_msgs::PointCloud2 msg =
      cloud_message(scan.stamp, scan.frame_id, scan.points.size(), "time",
                    sensor_msgs::PointField::FLOAT32, pack_points(scan.points, &PointXYZIRT::time));
  msg.header.seq = impl_->scan_seq++;
  impl_->bag.write(topic, to_ros(receive_stamp), msg);
}

namespace {
sensor_msgs::FluidPressure pressure_message(const PressureSample& sample, const std::string& frame,
                                            std::uint32_t seq) {
  sensor_msgs::FluidPressure msg;
  msg.header.stamp = to_ros(sample.stamp);
  msg.header.frame_id = frame;
  msg.header.seq = seq;
  msg.fluid_pressure = sample.pressure_pa;
  msg.variance = sample.variance;
  return msg;
}
}  // namespace

void BagWriter::write_pressure(const std::string& topic, const PressureSample& sample,
                               const std::string& frame_id) {
  if (impl_->ros2)
    return impl_->ros2->write(topic, ros2::fluid_pressure_type(), sample.stamp,
                              ros2::fluid_pressure(sample, frame_id));
  const auto msg = pressure_message(sample, frame_id, impl_->pressure_seq++);
  impl_->bag.write(topic, msg.header.stamp, msg);
}

void BagWriter::write_pressure(const std::string& topic, const PressureSample& sample,
                               double receive_stamp) {
  if (impl_->ros2)
    return impl_->ros2->write(topic, ros2::fluid_pressure_type(), receive_stamp,
                              ros2::fluid_pressure(sample, "barometer"));
  const auto msg = pressure_message(sample, "barometer", impl_->pressure_seq++);
  impl_->bag.write(topic, to_ros(receive_stamp), msg);
}

template <typename Message>
static void write_message(rosbag::Bag& bag, const std::string& topic, const ros::Time& t,
                          const Message& msg, bool latched) {
  if (latched)
    bag.write(topic, t, msg, latched_header<Message>());
  else
    bag.write(topic, t, msg);
}

void BagWriter::write_map_cloud(const std::string& topic, double stamp,
                                const std::vector<MapPoint>& points, bool latched) {
  if (impl_->ros2)
    return impl_->ros2->write(
        topic, ros2::point_cloud2_type(), stamp,
        ros2::point_cloud2(stamp, "map", static_cast<std::uint32_t>(points.size()),
                           written_fields("floor", 5), pack_points(points, &MapPoint::floor)),
        latched);
  sensor_msgs::PointCloud2 msg =
      cloud_message(stamp, "map", points.size(), "floor", sensor_msgs::PointField::INT32,
                    pack_points(points, &MapPoint::floor));
  write_message(impl_->bag, topic, msg.header.stamp, msg, latched);
}

void BagWriter::write_pose(const std::string& topic, const StampedPose& pose) {
  if (impl_->ros2)
    return impl_->ros2->write(topic, ros2::pose_stamped_type(), pose.stamp,
                              ros2::pose_stamped(pose, "map"));
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = to_ros(pose.stamp);
  msg.header.frame_id = "map";
  msg.pose = to_pose(pose);
  impl_->bag.write(topic, msg.header.stamp, msg);
}

void BagWriter::write_int(const std::string& topic, double stamp, int value) {
  if (impl_->ros2) return impl_->ros2->write(topic, ros2::int32_type(), stamp, ros2::int32(value));
  std_msgs::Int32 msg;
  msg.data = value;
  impl_->bag.write(topic, to_ros(stamp), msg);
}

void BagWriter::write_text(const std::string& topic, double stamp, const std::string& text,
                           bool latched) {
  if (impl_->ros2)
    return impl_->ros2->write(topic, ros2::string_type(), stamp, ros2::string(text), latched);
  std_msgs::String msg;
  msg.data = text;
  write_message(impl_->bag, topic, to_ros(stamp), msg, latched);
}

void BagWriter::write_markers(const std::string& topic, double stamp,
                              const std::vector<Marker>& markers, bool latched) {
  if (impl_->ros2)
    return impl_->ros2->write(topic, ros2::marker_array_type(), stamp,
                              ros2::marker_array(stamp, markers, "map"), latched);
  visualization_msgs::MarkerArray msg;
  for (const Marker& m : markers) {
    visualization_msgs::Marker v;
    v.header.stamp = to_ros(stamp);
    v.header.frame_id = "map";
    v.ns = m.ns;
    v.id = m.id;
    v.type = m.cylinder ? visualization_msgs::Marker::CYLINDER : visualization_msgs::Marker::CUBE;
    v.action = visualization_msgs::Marker::ADD;
    v.pose.position.x = m.x;
    v.pose.position.y = m.y;
    v.pose.position.z = m.z;
    v.pose.orientation.z = std::sin(m.yaw_rad / 2);
    v.pose.orientation.w = std::cos(m.yaw_rad / 2);
    v.scale.x = m.size_x;
    v.scale.y = m.size_y;
    v.scale.z = m.size_z;
    v.color.r = m.r;
    v.color.g = m.g;
    v.color.b = m.b;
    v.color.a = m.a;
    msg.markers.push_back(v);
  }
  write_message(impl_->bag, topic, to_ros(stamp), msg, latched);
}

void BagWriter::write_path(const std::string& topic, double stamp,
                           const std::vector<StampedPose>& poses, bool latched) {
  if (impl_->ros2)
    return impl_->ros2->write(topic, ros2::path_type(), stamp, ros2::path(stamp, poses, "map"),
                              latched);
  nav_msgs::Path msg;
  msg.header.stamp = to_ros(stamp);
  msg.header.frame_id = "map";
  for (const StampedPose& p : poses) {
    geometry_msgs::PoseStamped ps;
    ps.header.stamp = to_ros(p.stamp);
    ps.header.frame_id = "map";
    ps.pose = to_pose(p);
    msg.poses.push_back(ps);
  }
  write_message(impl_->bag, topic, msg.header.stamp, msg, latched);
}

void BagWriter::close() {
  if (impl_->ros2) return impl_->ros2->mcap.close();
  if (!impl_->open) return;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    impl_->open = false;
    std::error_code ec;
    fs::remove(impl_->part, ec);
    throw InputError("cannot finish bag '" + impl_->path + "': " + e.what());
  }
  impl_->open = false;
  std::error_code ec;
  fs::rename(impl_->part, impl_->path, ec);
  if (ec) throw InputError("cannot write bag '" + impl_->path + "': " + ec.message());
}

}  // namespace munes::io
