// The walls' top view: where a keyframe stands relative to another, and
// when its walls cannot say (a corridor without openings).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "munes/loop/wall_image.hpp"

using namespace munes::loop;

namespace {

constexpr double kSensorHeight = 0.75;

// Vertical panels 0-2.5 m high along segments (x0, y0) - (x1, y1), world frame.
std::vector<Eigen::Vector3f> panels(const std::vector<Eigen::Vector4d>& segments) {
  std::vector<Eigen::Vector3f> pts;
  for (const Eigen::Vector4d& s : segments) {
    const Eigen::Vector2d a = s.head<2>(), b = s.tail<2>();
    const double length = (b - a).norm();
    for (double u = 0; u <= length; u += 0.1)
      for (double h = 0; h <= 2.5; h += 0.1) {
        const Eigen::Vector2d p = a + (b - a) * (u / length);
        pts.emplace_back(p.x(), p.y(), h);
      }
  }
  return pts;
}

// A room-like place: 12 random panels within 12 m.
std::vector<Eigen::Vector3f> place(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector4d> segments;
  for (int w = 0; w < 12; ++w) {
    const double r = 2 + 10 * u(rng), a = 2 * M_PI * u(rng), facing = 2 * M_PI * u(rng);
    const double half = 0.5 + 2.5 * u(rng);
    const Eigen::Vector2d c(r * std::cos(a), r * std::sin(a)),
        d(std::cos(facing), std::sin(facing));
    segments.emplace_back((c - half * d).x(), (c - half * d).y(), (c + half * d).x(),
                          (c + half * d).y());
  }
  return panels(segments);
}

WallImage seen_from(const std::vector<Eigen::Vector3f>& world, double x, double y, double yaw) {
  const Eigen::Isometry3f sensor =
      Eigen::Translation3f(x, y, kSensorHeight) *
      Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ());
  std::vector<LevelPoint> pts;
  for (const Eigen::Vector3f& p : world) pts.push_back(sensor.inverse() * p);
  return make_wall_image(pts, kSensorHeight);
}

}  // namespace

TEST(WallImage, OnlyWallHeightsCount) {
  // Floor and ceiling returns only: no wall cell.
  std::vector<LevelPoint> pts;
  for (double x = -5; x <= 5; x += 0.2)
    pts.emplace_back(x, 1.0, -kSensorHeight), pts.emplace_back(x, -1.0, 3.0 - kSensorHeight);
  EXPECT_TRUE(make_wall_image(pts, kSensorHeight).points.empty());
  // One return at wall height 5 m ahead: one point, in its cell.
  const WallImage one = make_wall_image({LevelPoint(5.1f, 0.1f, 0.5f)}, kSensorHeight);
  ASSERT_EQ(one.points.size(), 1u);
  EXPECT_NEAR(one.points[0].x(), 5.125, 1e-5);
  EXPECT_NEAR(one.points[0].y(), 0.125, 1e-5);
}

TEST(WallImage, PlacesTheQueryWhereItStands) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto world = place(seed);
    const WallImage candidate = seen_from(world, 0, 0, 0);
    const double x = 1.0, y = -0.5, yaw = 0.7;
    const PlaceOffset o = place_offset(seen_from(world, x, y, yaw), candidate, yaw);
    EXPECT_NEAR(o.offset.x(), x, 0.5) << seed;  // a cell
    EXPECT_NEAR(o.offset.y(), y, 0.5) << seed;
    EXPECT_GT(o.overlap, 0.9) << seed;
    EXPECT_LT(o.runner_up, 0.85 * o.overlap) << seed;
  }
}

TEST(WallImage, AnotherPlaceFitsNowhere) {
  const WallImage candidate = seen_from(place(1), 0, 0, 0);
  for (std::uint64_t other = 2; other <= 5; ++other)
    EXPECT_LT(place_offset(seen_from(place(other), 0, 0, 0), candidate, 0).overlap, 0.8) << other;
}

TEST(WallImage, ACorridorWithoutOpeningsIsARidge) {
  // Two walls 2 m apart, 80 m long: seen from 3 m further along, the walls
  // fit anywhere along the corridor.
  const auto corridor = panels({{-40, -1, 40, -1}, {-40, 1, 40, 1}});
  const PlaceOffset o = place_offset(seen_from(corridor, 3, 0, 0), seen_from(corridor, 0, 0, 0), 0);
  EXPECT_GT(o.overlap, 0.9);
  EXPECT_GT(o.runner_up, 0.85 * o.overlap);
  // A side corridor 3 m wide and the corridor's end: now the walls place
  // the sensor (a doorway or two would not: they are a few cells of many).
  const auto placed = panels({{-40, -1, 12, -1},
                              {-40, 1, 4, 1},
                              {7, 1, 12, 1},
                              {4, 1, 4, 10},
                              {7, 1, 7, 10},
                              {12, -1, 12, 1}});
  const PlaceOffset p = place_offset(seen_from(placed, 1, 0, 0), seen_from(placed, 0, 0, 0), 0);
  EXPECT_NEAR(p.offset.x(), 1.0, 0.5);
  EXPECT_NEAR(p.offset.y(), 0.0, 0.5);
  EXPECT_LT(p.runner_up, 0.85 * p.overlap);
}
