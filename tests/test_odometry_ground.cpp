// The LiDAR-only gravity reference: the floor under the sensor, its use as a
// level prior in registration, and the position prior that pins a jump.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "munes/odometry/ground_plane.hpp"
#include "munes/odometry/lidar_odometry.hpp"
#include "munes/odometry/local_map.hpp"
#include "munes/odometry/preprocessing.hpp"
#include "munes/odometry/registration.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/lidar.hpp"
#include "munes/sim/scenario.hpp"
#include "munes/sim/simulate.hpp"
#include "support/box_scene.hpp"
#include "support/still_scan.hpp"

using namespace munes;
using namespace munes::odometry;

namespace {

constexpr double kDeg = M_PI / 180;

sim::RayCaster room(double x, double y) { return test::box_scene(x, y, 0.2); }

std::vector<Eigen::Vector3d> scan_at(const sim::RayCaster& caster, const Eigen::Isometry3d& at,
                                     double noise = 0.03) {
  return positions(crop_scan(test::still_scan(caster, at, noise, 0.4, 7), {}).points);
}

Eigen::Isometry3d tilted(const Eigen::Vector3d& at, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = at;
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

double tilt_deg(const Eigen::Matrix3d& attitude, const Eigen::Vector3d& normal_in_sensor) {
  return std::acos(std::min(1.0, (attitude * normal_in_sensor).z())) / kDeg;
}

// Fits the floor in still scans of a simulated run (seed 1) at the times
// `times(segment)` gives for each stairs segment, and hands each fit to
// `visit(t, sensor pose, fit)`.
template <typename Times, typename Visit>
void fit_around_stairs(const std::string& preset, const std::string& scenario, Times times,
                       Visit visit) {
  const sim::BuildingSpec spec = sim::building_preset(preset);
  const sim::BuildingGeometry geometry = sim::build_geometry(spec);
  const sim::RayCaster caster(geometry.solids);
  const sim::Motion motion = sim::plan_scenario(spec, geometry, scenario, 1);
  const Eigen::Isometry3d mount = Eigen::Translation3d(0, 0, 0.75) * Eigen::Isometry3d::Identity();
  for (const sim::MotionSegment& s : motion.segments) {
    if (s.kind != "stairs") continue;
    for (double t : times(s)) {
      const Eigen::Isometry3d at = sim::sensor_pose(motion, mount, t);
      visit(t, at, fit_ground_plane(voxel_downsample(scan_at(caster, at), 0.15), at.linear()));
    }
  }
}

}  // namespace

TEST(GroundPlane, FindsTheFloorOfATiltedSensorToAHundredthOfADegree) {
  const sim::RayCaster caster = room(16, 12);
  const Eigen::Isometry3d at = tilted({8, 6, 0.75}, 2 * kDeg, -3 * kDeg, 30 * kDeg);
  const auto ground = fit_ground_plane(voxel_downsample(scan_at(caster, at), 0.15), at.linear());
  ASSERT_TRUE(ground.has_value());
  EXPECT_LT(tilt_deg(at.linear(), ground->normal), 0.1);
  EXPECT_NEAR(ground->height, 0.75, 0.01);
  EXPECT_GT(ground->spread, 1.0);
}

TEST(GroundPlane, APredictionOffByDegreesDoesNotComeBackAsTheFloor) {
  // The band is chosen with the predicted attitude; the plane must still be
  // the floor's, or none, never the prediction's tilt.
  const sim::RayCaster caster = room(16, 12);
  const Eigen::Isometry3d at = tilted({8, 6, 0.75}, 0, 0, 0);
  const std::vector<Eigen::Vector3d> points = voxel_downsample(scan_at(caster, at), 0.15);
  for (double error : {-4.0, -2.0, 2.0, 4.0}) {
    const Eigen::Matrix3d predicted = tilted({0, 0, 0}, 0, error * kDeg, 0).linear();
    const auto ground = fit_ground_plane(points, predicted);
    if (ground) EXPECT_LT(tilt_deg(at.linear(), ground->normal), 0.2) << error;
  }
}

TEST(GroundPlane, OnAFlightOfStairsGivesNothingOrALevelTread) {
  int scans = 0;
  fit_around_stairs(
      "building1", "stairs",
      [](const sim::MotionSegment& s) {
        std::vector<double> times;
        for (double t = s.t_start; t <= s.t_end; t += 0.7) times.push_back(t);
        return times;
      },
      [&](double t, const Eigen::Isometry3d& at, const std::optional<GroundPlane>& ground) {
        ++scans;
        // A slab through the treads' edges (30 deg) would be far off; the
        // floor at the foot of a flight, a small patch, comes within a degree.
        if (ground) EXPECT_LT(tilt_deg(at.linear(), ground->normal), 1.0) << "t = " << t;
      });
  EXPECT_GT(scans, 20);
}

TEST(LevelPrior, PullsRollAndPitchToTheFloorAgainstATiltedMap) {
  // The map was built 2 deg pitched (drift); the scan is level and sees the
  // floor. Alone the registration follows the map, with the prior the floor.
  const sim::RayCaster caster = room(16, 12);
  const Eigen::Isometry3d at = tilted({8, 6, 0.75}, 0, 0, 0);
  const std::vector<Eigen::Vector3d> local = scan_at(caster, at, 0.0);
  const Eigen::Isometry3d drifted = tilted({8, 6, 0.75}, 0, 2 * kDeg, 0);
  LocalMap map;
  std::vector<Eigen::Vector3d> world = voxel_downsample(local, 0.15);
  for (Eigen::Vector3d& p : world) p = drifted * p;
  map.update(world, drifted.translation());
  const std::vector<Eigen::Vector3d> source = voxel_downsample(local, 0.3);

  const RegistrationResult alone = register_scan(source, map, at, 0.5, 0.05);
  ASSERT_FALSE(alone.failed);
  const auto ground = fit_ground_plane(voxel_downsample(local, 0.15), at.linear());
  ASSERT_TRUE(ground.has_value());
  EXPECT_NEAR(tilt_deg(alone.pose.linear(), ground->normal), 2.0, 0.2);

  RegistrationPriors priors;
  priors.level = {ground->normal, 20.0};
  const RegistrationResult held = register_scan(source, map, at, 0.5, 0.05, {}, priors);
  ASSERT_FALSE(held.failed);
  EXPECT_LT(tilt_deg(held.pose.linear(), ground->normal), 0.3);
}

TEST(PositionPrior, PinsTheTranslationAndLeavesTheRotationToTheScan) {
  const sim::RayCaster caster = room(16, 12);
  const Eigen::Isometry3d at = tilted({8, 6, 0.75}, 0, 0, 0);
  const std::vector<Eigen::Vector3d> local = scan_at(caster, at, 0.0);
  LocalMap map;
  std::vector<Eigen::Vector3d> world = voxel_downsample(local, 0.15);
  for (Eigen::Vector3d& p : world) p = at * p;
  map.update(world, at.translation());
  const std::vector<Eigen::Vector3d> source = voxel_downsample(local, 0.3);
  // Start 1 deg off in yaw; pin the position 8 cm off in x.
  const Eigen::Isometry3d start = tilted({8, 6, 0.75}, 0, 0, 1 * kDeg);
  RegistrationPriors priors;
  priors.position = {Eigen::Vector3d(8.08, 6, 0.75), 100.0};
  const RegistrationResult r = register_scan(source, map, start, 0.5, 0.1, {}, priors);
  ASSERT_FALSE(r.failed);
  EXPECT_NEAR(r.pose.translation().x(), 8.08, 0.01);
  const double yaw = std::atan2(r.pose.linear()(1, 0), r.pose.linear()(0, 0));
  EXPECT_LT(std::abs(yaw), 0.3 * kDeg);
}

TEST(GroundPlane, FindsTheFloorBesideAStairwell) {
  // Walking up to a flight and off it, the robot sees the flights below
  // through the stairwell's well: points under the floor, which is still
  // the floor, and a floor missed here leaves a tilt carried out of the
  // stairwell to drift z on the next storey.
  int scans = 0, found = 0;
  fit_around_stairs(
      "tower5", "tour",
      [](const sim::MotionSegment& s) {
        return std::vector<double>{s.t_start - 3.0, s.t_start - 1.5, s.t_end + 1.5, s.t_end + 3.0};
      },
      [&](double t, const Eigen::Isometry3d& at, const std::optional<GroundPlane>& ground) {
        ++scans;
        if (!ground) return;
        ++found;
        EXPECT_LT(tilt_deg(at.linear(), ground->normal), 0.1) << "t = " << t;
      });
  EXPECT_GE(scans, 16);
  EXPECT_GE(found, scans * 3 / 4) << found << " of " << scans;
}

TEST(GroundPlane, ATiltSearchFindsTheFloorUnderAMountPitchedTenDegrees) {
  // The level search's candidates lie 1.2 m +- 2 m below a sensor pitched 10
  // deg over 12 m; the tilt search finds the floor and its normal.
  const sim::RayCaster room = test::box_scene(12, 8, 0.2);
  const Eigen::Isometry3d at = Eigen::Translation3d(6, 4, 1.2) *
                               Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitY());
  const Scan scan = test::still_scan(room, at, 0.01, 0.4, 3);
  std::vector<Eigen::Vector3d> points;
  for (const PointXYZIRT& p : scan.points) points.emplace_back(p.x, p.y, p.z);
  EXPECT_FALSE(fit_ground_plane(points, Eigen::Matrix3d::Identity(), {}));
  const std::optional<GroundPlane> g = find_ground_plane(points, {});
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->height, 1.2, 0.02);
  const Eigen::Vector3d up = at.linear().transpose() * Eigen::Vector3d::UnitZ();  // sensor frame
  EXPECT_LT(std::acos(std::min(1.0, g->normal.dot(up))) * 180 / M_PI, 0.1);
}

TEST(LidarOdometry, AFrameWithoutAFloorAtFirstIsLevelledWhereOneShows) {
  // building1's stairs run from a mount 1.2 m high pitched 10 deg: after a
  // few seconds the odometry's z is up and the sensor stands 1.2 m above
  // the floor, whichever scan first showed it.
  sim::SimulationConfig c;
  c.scenario = "stairs";
  c.seed = 1;
  c.duration = 12;
  c.lidar.azimuth_step_deg = 0.5;
  c.mount = Eigen::Translation3d(0.1, 0, 1.2) *
            Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitY());
  LidarOdometry odometry;
  bool levelled_later = false;
  sim::SimulationSink sink;
  sink.on_scan = [&](const Scan& s) {
    levelled_later = odometry.process(s).frame_levelled || levelled_later;
  };
  sim::simulate(sim::building_preset("building1"), c, sink);
  EXPECT_NEAR(odometry.sensor_height(), 1.2, 0.03);
  const Eigen::Matrix3d last = odometry.trajectory().back().orientation.toRotationMatrix();
  // The sensor's z axis is the mount's 10 deg from up, the robot walking level.
  const double tilt = std::acos(std::min(1.0, last.col(2).z())) * 180 / M_PI;
  EXPECT_NEAR(tilt, 10.0, 0.5) << "levelled after the first scan: " << levelled_later;
}
