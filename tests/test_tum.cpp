#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "munes/core/error.hpp"
#include "munes/io/tum.hpp"

using namespace munes;
namespace fs = std::filesystem;

namespace {

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("munes_test_tum_" + name)).string();
}

std::string error_of(const std::string& text) {
  const std::string path = temp_path("bad.tum");
  std::ofstream(path) << text;
  try {
    io::read_tum(path);
  } catch (const InputError& e) {
    fs::remove(path);
    return e.what();
  }
  fs::remove(path);
  return "no error";
}

}  // namespace

TEST(Tum, RoundTripKeepsEveryBitOfEpochStamps) {
  std::vector<StampedPose> poses;
  for (int i = 0; i < 20; ++i) {
    StampedPose p;
    p.stamp = 1673400472.138016708 + i * 0.1 + 1e-7;  // epoch stamps need all 17 digits
    p.position = {i / 3.0, -std::sqrt(2.0) * i, 1e-12 * i};
    p.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.37 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    poses.push_back(p);
  }
  const std::string path = temp_path("roundtrip.tum");
  io::write_tum(path, poses);
  EXPECT_FALSE(fs::exists(path + ".part"));
  const Trajectory back = io::read_tum(path);
  fs::remove(path);
  ASSERT_EQ(back.poses().size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(back.poses()[i].stamp, poses[i].stamp);
    EXPECT_EQ(back.poses()[i].position, poses[i].position);
    EXPECT_NEAR(back.poses()[i].orientation.angularDistance(poses[i].orientation), 0.0, 1e-15);
  }
}

TEST(Tum, ReadsCommentsBlankLinesAndNormalisesQuaternions) {
  const std::string path = temp_path("comments.tum");
  std::ofstream(path) << "# timestamp tx ty tz qx qy qz qw\n\n"
                         "2.0 1 2 3 0 0 0 2\r\n"
                         "  # indented comment\n"
                         "1.5\t0 0 0 0 0 1 1\n";
  const Trajectory tr = io::read_tum(path);
  fs::remove(path);
  ASSERT_EQ(tr.poses().size(), 2u);
  EXPECT_EQ(tr.poses()[0].stamp, 1.5);  // sorted by stamp
  EXPECT_NEAR(tr.poses()[0].orientation.z(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(tr.poses()[1].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(tr.poses()[1].orientation.w(), 1.0);
}

TEST(Tum, ErrorsNameTheLine) {
  EXPECT_NE(error_of("# header\n1 2 3 4 5 6 7 1\n1 2 3\n").find("line 3: 3 values"),
            std::string::npos);
  EXPECT_NE(error_of("1 2 3 4 5 6 7 x\n").find("line 1: 'x' is not a number"), std::string::npos);
  EXPECT_NE(error_of("1 2 3 4 5 6 7 8 9\n").find("line 1: more than 8"), std::string::npos);
  EXPECT_NE(error_of("1 2 3 4 0 0 0 0\n").find("quaternion is zero"), std::string::npos);
  EXPECT_NE(error_of("1 nan 3 4 0 0 0 1\n").find("not finite"), std::string::npos);
  EXPECT_NE(error_of("1 2.5.5 3 4 0 0 0 1\n").find("'2.5.5'"), std::string::npos);
}

TEST(Tum, MissingFileIsAnInputErrorAndEmptyFileIsEmpty) {
  EXPECT_THROW(io::read_tum(temp_path("does_not_exist.tum")), InputError);
  const std::string path = temp_path("empty.tum");
  std::ofstream(path) << "# nothing\n";
  EXPECT_TRUE(io::read_tum(path).empty());
  fs::remove(path);
}

TEST(Tum, UnwritablePathIsAnInputErrorAndLeavesNothing) {
  const std::string path = temp_path("no_such_dir") + "/out.tum";
  EXPECT_THROW(io::write_tum(path, {StampedPose{}}), InputError);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".part"));
}
