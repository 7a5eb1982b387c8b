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

#include "munes/core/error.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/input_file.hpp"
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

struct BagWriter::Impl {
  std::string path;
  std::string part;
  rosbag::Bag bag;
  bool open = false;
  std::uint32_t scan_seq = 0;
  std::uint32_t pressure_seq = 0;
};

BagWriter::BagWriter(const std::string& path, BagCompression compression)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->part = path + ".part";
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

sensor_msgs::PointField point_field(const char* name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

// An unorganised cloud of n points, x y z intensity (float32) ring (uint16)
// and one more 4-byte field: point_step 22, data sized, to be filled.
sensor_msgs::PointCloud2 cloud_message(double stamp, const std::string& frame, std::size_t n,
                                       const char* last_field, std::uint8_t last_type) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = to_ros(stamp);
  msg.header.frame_id = frame;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(n);
  using F = sensor_msgs::PointField;
  msg.fields = {point_field("x", 0, F::FLOAT32),    point_field("y", 4, F::FLOAT32),
                point_field("z", 8, F::FLOAT32),    point_field("intensity", 12, F::FLOAT32),
                point_field("ring", 16, F::UINT16), point_field(last_field, 18, last_type)};
  msg.is_bigendian = false;
  msg.point_step = 22;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.resize(static_cast<std::size_t>(msg.row_step));
  return msg;
}

// One point in cloud_message's layout.
template <typename Point, typename Last>
std::uint8_t* put_point(std::uint8_t* out, const Point& p, const Last& last) {
  std::memcpy(out + 0, &p.x, 4);
  std::memcpy(out + 4, &p.y, 4);
  std::memcpy(out + 8, &p.z, 4);
  std::memcpy(out + 12, &p.intensity, 4);
  std::memcpy(out + 16, &p.ring, 2);
  std::memcpy(out + 18, &last, 4);
  return out + 22;
}

}  // namespace

void BagWriter::write_scan(const std::string& topic, const Scan& scan) {
  write_scan(topic, scan, scan.stamp);
}

void BagWriter::write_scan(const std::string& topic, const Scan& scan, double receive_stamp) {
  sensor_msgs::PointCloud2 msg = cloud_message(scan.stamp, scan.frame_id, scan.points.size(),
                                               "time", sensor_msgs::PointField::FLOAT32);
  msg.header.seq = impl_->scan_seq++;
  std::uint8_t* out = msg.data.data();
  for (const PointXYZIRT& p : scan.points) out = put_point(out, p, p.time);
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
  const auto msg = pressure_message(sample, frame_id, impl_->pressure_seq++);
  impl_->bag.write(topic, msg.header.stamp, msg);
}

void BagWriter::write_pressure(const std::string& topic, const PressureSample& sample,
                               double receive_stamp) {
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
  sensor_msgs::PointCloud2 msg =
      cloud_message(stamp, "map", points.size(), "floor", sensor_msgs::PointField::INT32);
  std::uint8_t* out = msg.data.data();
  for (const MapPoint& p : points) out = put_point(out, p, p.floor);
  write_message(impl_->bag, topic, msg.header.stamp, msg, latched);
}

void BagWriter::write_pose(const std::string& topic, const StampedPose& pose) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = to_ros(pose.stamp);
  msg.header.frame_id = "map";
  msg.pose = to_pose(pose);
  impl_->bag.write(topic, msg.header.stamp, msg);
}

void BagWriter::write_int(const std::string& topic, double stamp, int value) {
  std_msgs::Int32 msg;
  msg.data = value;
  impl_->bag.write(topic, to_ros(stamp), msg);
}

void BagWriter::write_text(const std::string& topic, double stamp, const std::string& text,
                           bool latched) {
  std_msgs::String msg;
  msg.data = text;
  write_message(impl_->bag, topic, to_ros(stamp), msg, latched);
}

void BagWriter::write_markers(const std::string& topic, double stamp,
                              const std::vector<Marker>& markers, bool latched) {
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
