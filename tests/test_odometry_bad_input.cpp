// Bad input does not crash the odometry: empty scans and stamps that go
// backwards are skipped with a reason, NaN/inf points are dropped, a missing
// time field turns deskewing off; each problem is reported once.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include "munes/io/tum.hpp"
#include "munes/odometry/lidar_odometry.hpp"
#include "munes/sim/simulate.hpp"

using namespace munes;
namespace fs = std::filesystem;

namespace {

/// A few seconds of building1 at a coarse azimuth (fast to simulate).
std::vector<Scan> short_run(double seconds) {
  std::vector<Scan> scans;
  sim::SimulationConfig c;
  c.scenario = "same-floor";
  c.seed = 1;
  c.duration = seconds;
  c.lidar.azimuth_step_deg = 0.8;
  sim::SimulationSink sink;
  sink.on_scan = [&](const Scan& s) { scans.push_back(s); };
  sim::simulate(sim::building_preset("building1"), c, sink);
  return scans;
}

struct Recorder {
  std::vector<std::string> lines;
  std::function<void(const std::string&)> sink() {
    return [this](const std::string& m) { lines.push_back(m); };
  }
  int count(const std::string& needle) const {
    int n = 0;
    for (const std::string& l : lines) n += l.find(needle) != std::string::npos;
    return n;
  }
};

}  // namespace

TEST(OdometryBadInput, EmptyScanAndBackwardStampsAreSkipped) {
  std::vector<Scan> scans = short_run(1.0);
  ASSERT_GE(scans.size(), 5u);
  Recorder log;
  odometry::LidarOdometry odom({}, log.sink());
  EXPECT_TRUE(odom.process(scans[0]).accepted);
  EXPECT_TRUE(odom.process(scans[1]).accepted);
  Scan empty = scans[2];
  empty.points.clear();
  const odometry::OdometryStep e = odom.process(empty);
  EXPECT_FALSE(e.accepted);
  EXPECT_EQ(e.skip_reason, "no points");
  const odometry::OdometryStep back = odom.process(scans[0]);  // earlier stamp
  EXPECT_FALSE(back.accepted);
  EXPECT_EQ(back.skip_reason, "stamp goes backwards");
  EXPECT_FALSE(odom.process(scans[1]).accepted);  // same stamp
  EXPECT_TRUE(odom.process(scans[2]).accepted);   // the run goes on
  EXPECT_EQ(odom.trajectory().size(), 3u);
  EXPECT_EQ(odom.summary().skipped, 3u);
  EXPECT_EQ(log.count("skipped"), 3);
}

TEST(OdometryBadInput, NonFinitePointsAreDroppedAndReportedOnce) {
  std::vector<Scan> scans = short_run(1.0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (Scan& s : scans)
    for (std::size_t i = 0; i < s.points.size(); i += 7) {
      s.points[i].x = (i % 2) ? nan : inf;
    }
  Recorder log;
  odometry::LidarOdometry odom({}, log.sink());
  for (const Scan& s : scans) {
    const odometry::OdometryStep st = odom.process(s);
    ASSERT_TRUE(st.accepted);
    EXPECT_TRUE(st.pose.position.allFinite());
  }
  EXPECT_EQ(log.count("NaN or inf"), 1);
  EXPECT_GT(odom.summary().non_finite_points, scans.size() * 1000);
  // The robot barely moved in the first second: the estimate stays close.
  EXPECT_LT(odom.trajectory().back().position.norm(), 0.5);
}

TEST(OdometryBadInput, MissingTimeFieldTurnsDeskewingOffOnce) {
  std::vector<Scan> scans = short_run(1.0);
  for (Scan& s : scans) {
    s.has_time = false;
    s.has_ring = false;
    for (PointXYZIRT& p : s.points) p.time = 0, p.ring = 0;
  }
  Recorder log;
  odometry::LidarOdometry odom({}, log.sink());
  for (const Scan& s : scans) EXPECT_TRUE(odom.process(s).accepted);
  EXPECT_EQ(log.count("deskewing is off"), 1);
  EXPECT_EQ(log.count("no ring field"), 1);
  EXPECT_EQ(odom.trajectory().size(), scans.size());
}

TEST(OdometryBadInput, AllPointsOutOfRangeIsSkippedNotFatal) {
  std::vector<Scan> scans = short_run(0.5);
  Scan tiny = scans[1];
  for (PointXYZIRT& p : tiny.points) p.x = p.y = p.z = 0.01f;  // inside min range
  odometry::LidarOdometry odom;
  EXPECT_TRUE(odom.process(scans[0]).accepted);
  const odometry::OdometryStep s = odom.process(tiny);
  EXPECT_FALSE(s.accepted);
  EXPECT_NE(s.skip_reason.find("valid points in range"), std::string::npos);
}

TEST(OdometryCli, BagToTumOnePoseAScanAndCleanErrors) {
  const fs::path dir = fs::temp_directory_path() / "munes_odometry_cli";
  fs::remove_all(dir);
  const std::string cli = MUNES_CLI;
  ASSERT_EQ(std::system((cli +
                         " simulate -q --scenario same-floor --building building1 --seed 2 "
                         "--duration 2 --azimuth-step 0.8 --out " +
                         dir.string())
                            .c_str()),
            0);
  const fs::path out = dir / "odom.tum";
  ASSERT_EQ(std::system((cli + " odometry -q --bag " + (dir / "run.bag").string() + " --out " +
                         out.string())
                            .c_str()),
            0);
  const Trajectory est = io::read_tum(out.string());
  const Trajectory gt = io::read_tum((dir / "groundtruth.tum").string());
  ASSERT_EQ(est.poses().size(), 20u);  // 2 s at 10 Hz
  // Stamped with the scan header stamps, which lie on the ground-truth grid.
  EXPECT_NEAR(est.poses()[3].stamp - est.poses()[0].stamp, 0.3, 1e-6);
  EXPECT_NEAR(est.poses().front().stamp, gt.poses().front().stamp, 1e-6);
  // Errors: a missing bag, a topic that is not there; no output left behind.
  const fs::path bad = dir / "bad.tum";
  EXPECT_EQ(WEXITSTATUS(std::system((cli + " odometry --bag " + (dir / "nope.bag").string() +
                                     " --out " + bad.string() + " 2>/dev/null")
                                        .c_str())),
            2);
  EXPECT_EQ(WEXITSTATUS(std::system((cli + " odometry --bag " + (dir / "run.bag").string() +
                                     " --scan-topic /points --out " + bad.string() + " 2>/dev/null")
                                        .c_str())),
            2);
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(dir);
}
