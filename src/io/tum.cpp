#include "munes/io/tum.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>

#include "munes/core/error.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/input_file.hpp"

namespace munes::io {

namespace {

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

/// Parses exactly 8 numbers from `line`, or says what is wrong.
std::array<double, 8> parse_pose_line(const std::string& line, const std::string& where) {
  std::array<double, 8> v{};
  const char* p = line.data();
  const char* end = line.data() + line.size();
  std::size_t n = 0;
  while (true) {
    while (p < end && is_separator(*p)) ++p;
    if (p == end) break;
    if (n == 8) throw InputError(where + ": more than 8 values; expected 'time x y z qx qy qz qw'");
    if (*p == '+') ++p;
    auto [next, ec] = std::from_chars(p, end, v[n]);
    const char* word_end = p;
    while (word_end < end && !is_separator(*word_end)) ++word_end;
    if (ec != std::errc() || next != word_end)
      throw InputError(where + ": '" + std::string(p, word_end) + "' is not a number");
    if (!std::isfinite(v[n]))
      throw InputError(where + ": value " + std::to_string(n + 1) + " is not finite");
    p = word_end;
    ++n;
  }
  if (n != 8)
    throw InputError(where + ": " + std::to_string(n) +
                     " values; expected 8: 'time x y z qx qy qz qw'");
  return v;
}

}  // namespace

Trajectory read_tum(const std::string& path) {
  const std::string what = "trajectory '" + path + "'";
  std::ifstream in = open_input(path, what);
  std::vector<StampedPose> poses;
  std::string line;
  for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = what + " line " + std::to_string(line_no);
    const auto v = parse_pose_line(line, where);
    StampedPose pose;
    pose.stamp = v[0];
    pose.position = {v[1], v[2], v[3]};
    pose.orientation = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);  // w first in Eigen
    if (pose.orientation.norm() < 1e-9) throw InputError(where + ": quaternion is zero");
    pose.orientation.normalize();
    poses.push_back(pose);
  }
  if (in.bad()) throw InputError(what + ": read error");
  return Trajectory(std::move(poses));
}

void write_tum(const std::string& path, const std::vector<StampedPose>& poses) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# time x y z qx qy qz qw\n";
    char text[400];
    for (const StampedPose& p : poses) {
      const Eigen::Quaterniond& q = p.orientation;
      const double values[8] = {p.stamp, p.position.x(), p.position.y(), p.position.z(),
                                q.x(),   q.y(),          q.z(),          q.w()};
      char* at = text;
      for (int k = 0; k < 8; ++k) {
        if (k > 0) *at++ = ' ';
        at = std::to_chars(at, text + sizeof text, values[k]).ptr;  // shortest exact form
      }
      *at++ = '\n';
      out.write(text, at - text);
    }
  });
}

}  // namespace munes::io
