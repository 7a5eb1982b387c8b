#include "ros2_messages.hpp"

#include <cmath>

#include "munes/io/cdr.hpp"

namespace munes::io::ros2 {
namespace {

const std::string kRule =
    "\n================================================================================\n";

std::string uses(const char* type, const char* text) {
  return kRule + "MSG: " + type + "\n" + text;
}

const char* const kTime = "int32 sec\nuint32 nanosec\n";
const char* const kHeader = "builtin_interfaces/Time stamp\nstring frame_id\n";
const char* const kPoint = "float64 x\nfloat64 y\nfloat64 z\n";
const char* const kQuaternion = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
const char* const kPose = "Point position\nQuaternion orientation\n";

std::string header_uses() {
  return uses("std_msgs/Header", kHeader) + uses("builtin_interfaces/Time", kTime);
}
std::string pose_uses() {
  return uses("geometry_msgs/Pose", kPose) + uses("geometry_msgs/Point", kPoint) +
         uses("geometry_msgs/Quaternion", kQuaternion);
}

void put_pose(CdrWriter& w, const StampedPose& p) {
  w.put(p.position.x()).put(p.position.y()).put(p.position.z());
  w.put(p.orientation.x()).put(p.orientation.y()).put(p.orientation.z()).put(p.orientation.w());
}

}  // namespace

const MessageType& point_cloud2_type() {
  static const MessageType t{
      "sensor_msgs/msg/PointCloud2",
      std::string("std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\n"
                  "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\n"
                  "bool is_dense\n") +
          uses("sensor_msgs/PointField",
               "uint8 INT8 = 1\nuint8 UINT8 = 2\nuint8 INT16 = 3\nuint8 UINT16 = 4\n"
               "uint8 INT32 = 5\nuint8 UINT32 = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n"
               "string name\nuint32 offset\nuint8 datatype\nuint32 count\n") +
          header_uses()};
  return t;
}

const MessageType& fluid_pressure_type() {
  static const MessageType t{
      "sensor_msgs/msg/FluidPressure",
      std::string("std_msgs/Header header\nfloat64 fluid_pressure\nfloat64 variance\n") +
          header_uses()};
  return t;
}

const MessageType& pose_stamped_type() {
  static const MessageType t{"geometry_msgs/msg/PoseStamped",
                             std::string("std_msgs/Header header\ngeometry_msgs/Pose pose\n") +
                                 header_uses() + pose_uses()};
  return t;
}

const MessageType& path_type() {
  static const MessageType t{
      "nav_msgs/msg/Path",
      std::string("std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n") + header_uses() +
          uses("geometry_msgs/PoseStamped", "std_msgs/Header header\ngeometry_msgs/Pose pose\n") +
          pose_uses()};
  return t;
}

const MessageType& int32_type() {
  static const MessageType t{"std_msgs/msg/Int32", "int32 data\n"};
  return t;
}

const MessageType& string_type() {
  static const MessageType t{"std_msgs/msg/String", "string data\n"};
  return t;
}

const MessageType& marker_array_type() {
  static const MessageType t{
      "visualization_msgs/msg/MarkerArray",
      std::string("Marker[] markers\n") +
          uses("visualization_msgs/Marker",
               "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\n"
               "int32 LINE_STRIP=4\nint32 LINE_LIST=5\nint32 CUBE_LIST=6\nint32 SPHERE_LIST=7\n"
               "int32 POINTS=8\nint32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\n"
               "int32 TRIANGLE_LIST=11\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\n"
               "int32 DELETEALL=3\n"
               "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n"
               "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n"
               "builtin_interfaces/Duration lifetime\nbool frame_locked\n"
               "geometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\n"
               "string texture_resource\nsensor_msgs/CompressedImage texture\n"
               "UVCoordinate[] uv_coordinates\nstring text\nstring mesh_resource\n"
               "MeshFile mesh_file\nbool mesh_use_embedded_materials\n") +
          header_uses() + pose_uses() +
          uses("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n") +
          uses("std_msgs/ColorRGBA", "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n") +
          uses("builtin_interfaces/Duration", kTime) +
          uses("sensor_msgs/CompressedImage",
               "std_msgs/Header header\nstring format\nuint8[] data\n") +
          uses("visualization_msgs/UVCoordinate", "float32 u\nfloat32 v\n") +
          uses("visualization_msgs/MeshFile", "string filename\nuint8[] data\n")};
  return t;
}

std::vector<std::uint8_t> point_cloud2(double stamp, const std::string& frame, std::uint32_t width,
                                       const std::vector<PointFieldView>& fields,
                                       const std::vector<std::uint8_t>& data) {
  CdrWriter w;
  w.header(stamp, frame).put(std::uint32_t{1}).put(width);
  w.put(static_cast<std::uint32_t>(fields.size()));
  for (const PointFieldView& f : fields) w.text(f.name).put(f.offset).put(f.datatype).put(f.count);
  w.put(std::uint8_t{0}).put(kWrittenPointStep).put(kWrittenPointStep * width);
  w.put(static_cast<std::uint32_t>(data.size())).bytes(data.data(), data.size());
  w.put(std::uint8_t{1});
  return w.take();
}

std::vector<std::uint8_t> fluid_pressure(const PressureSample& s, const std::string& frame) {
  CdrWriter w;
  w.header(s.stamp, frame).put(s.pressure_pa).put(s.variance);
  return w.take();
}

std::vector<std::uint8_t> pose_stamped(const StampedPose& p, const std::string& frame) {
  CdrWriter w;
  w.header(p.stamp, frame);
  put_pose(w, p);
  return w.take();
}

std::vector<std::uint8_t> path(double stamp, const std::vector<StampedPose>& poses,
                               const std::string& frame) {
  CdrWriter w;
  w.header(stamp, frame).put(static_cast<std::uint32_t>(poses.size()));
  for (const StampedPose& p : poses) {
    w.header(p.stamp, frame);
    put_pose(w, p);
  }
  return w.take();
}

std::vector<std::uint8_t> int32(int value) {
  CdrWriter w;
  w.put(static_cast<std::int32_t>(value));
  return w.take();
}

std::vector<std::uint8_t> string(const std::string& text) {
  CdrWriter w;
  w.text(text);
  return w.take();
}

std::vector<std::uint8_t> marker_array(double stamp, const std::vector<Marker>& markers,
                                       const std::string& frame) {
  constexpr std::int32_t kCube = 1, kCylinder = 3, kAdd = 0;
  CdrWriter w;
  w.put(static_cast<std::uint32_t>(markers.size()));
  for (const Marker& m : markers) {
    w.header(stamp, frame).text(m.ns).put(static_cast<std::int32_t>(m.id));
    w.put(m.cylinder ? kCylinder : kCube).put(kAdd);
    StampedPose pose;
    pose.position = {m.x, m.y, m.z};
    pose.orientation = Eigen::Quaterniond(std::cos(m.yaw_rad / 2), 0, 0, std::sin(m.yaw_rad / 2));
    put_pose(w, pose);
    w.put(m.size_x).put(m.size_y).put(m.size_z);
    w.put(m.r).put(m.g).put(m.b).put(m.a);
    w.put(std::int32_t{0}).put(std::uint32_t{0});    // lifetime: forever
    w.put(std::uint8_t{0});                          // frame_locked
    w.put(std::uint32_t{0}).put(std::uint32_t{0});   // points, colors
    w.text("");                                      // texture_resource
    w.header(0, "").text("").put(std::uint32_t{0});  // texture
    w.put(std::uint32_t{0}).text("").text("");       // uv_coordinates, text, mesh_resource
    w.text("").put(std::uint32_t{0});                // mesh_file
    w.put(std::uint8_t{0});                          // mesh_use_embedded_materials
  }
  return w.take();
}

}  // namespace munes::io::ros2
