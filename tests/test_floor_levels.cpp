// A ride's dz from the floors' air: when the robot was in the car (the
// car's footprint against the odometry), and the dz with the car's air and
// a flight of stairs the LiDAR saw taken into account.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "munes/mapping/floor_levels.hpp"

using namespace munes;
using namespace munes::mapping;

namespace {

// 10 Hz scans: the robot walks along +x at 0.4 m/s from x = -4 to the car
// centre (x = 0, reached at 10 s), stands there until 40 s (walls seen all
// round from 12 s to 38 s when `walls_seen`), then walks on along +x.
std::vector<ScanRecord> car_visit(bool walls_seen) {
  std::vector<ScanRecord> scans;
  for (int k = 0; k <= 600; ++k) {
    ScanRecord s;
    s.stamp = 0.1 * k;
    const double x = s.stamp < 10 ? -4 + 0.4 * s.stamp : s.stamp < 40 ? 0 : 0.4 * (s.stamp - 40);
    s.odometry.translation() = Eigen::Vector3d(x, 0, 0.75);
    s.enclosed = s.stamp >= 12 && s.stamp <= 38;
    if (s.enclosed && walls_seen) {
      s.has_footprint = true;
      s.footprint.centre = {-x, 0};
      s.footprint.width_m = s.footprint.depth_m = 1.4;
    }
    scans.push_back(s);
  }
  return scans;
}

baro::Transition ride(double t_start, double t_end, double motion_start, double motion_end) {
  baro::Transition t;
  t.kind = transit::TransitionKind::kElevator;
  t.t_start = t_start, t.t_end = t_end;
  t.t_motion_start = motion_start, t.t_motion_end = motion_end;
  return t;
}

}  // namespace

TEST(TimeInCar, FromTheFootprintTheWallsDrew) {
  FloorLevelParams p;  // margin 0.3 m: inside while |x| <= 0.7 + 0.3
  const auto in_car = time_in_car(ride(10, 38, 15, 35), car_visit(true), p);
  ASSERT_TRUE(in_car.has_value());
  EXPECT_NEAR(in_car->first, 7.5, 0.051);    // x = -1.0
  EXPECT_NEAR(in_car->second, 42.5, 0.051);  // x = +1.0
}

TEST(TimeInCar, AnUnseenCarIsASquareRoundTheRobot) {
  FloorLevelParams p;  // 1.5 m side: inside while |x| <= 0.75 + 0.3
  const auto in_car = time_in_car(ride(10, 38, 15, 35), car_visit(false), p);
  ASSERT_TRUE(in_car.has_value());
  EXPECT_NEAR(in_car->first, 7.4, 0.051);
  EXPECT_NEAR(in_car->second, 42.6, 0.051);
}

TEST(TimeInCar, NoScanInTheRideGivesNothing) {
  EXPECT_FALSE(time_in_car(ride(100, 130, 105, 125), car_visit(true), {}).has_value());
}

TEST(RemeasureTransitions, TheCarsAirIsLeftOut) {
  // Floor 0 until the ride, floor at 3.5 m after it; in the car (7.5-42.5 s)
  // the air follows the shaft: +1 m of apparent altitude, doors open or
  // not. Noise 0.03 m, no drift.
  const std::vector<ScanRecord> scans = car_visit(true);
  std::vector<baro::AltitudeSample> altitudes;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.03);
  for (int k = 0; k <= 3000; ++k) {
    const double t = 0.02 * k;
    double z = t < 15 ? 0.0 : t < 35 ? 3.5 * (t - 15) / 20 : 3.5;
    if (t >= 7.5 && t <= 42.5) z += 1.0;
    altitudes.push_back({t, z + noise(rng)});
  }
  baro::FloorTrack track;
  track.transitions.push_back(ride(10, 38, 15, 35));
  track.transitions.back().dz_m = 4.0;  // what the car's air told the tracker
  ASSERT_EQ(remeasure_transitions(track, scans, altitudes, baro::FloorTrackerParams{}, {}), 1u);
  EXPECT_NEAR(track.transitions[0].dz_m, 3.5, 0.03);
  EXPECT_TRUE(std::isfinite(track.transitions[0].dz_sigma_m));
}
