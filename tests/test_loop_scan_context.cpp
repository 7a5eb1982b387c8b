// Scan Context and the per-floor loop search on synthetic places: walls of
// random length, height and position round a spot, seen from a sensor 0.75 m
// above the floor.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "munes/loop/loop_detector.hpp"
#include "support/random_panels.hpp"

using namespace munes::loop;

namespace {

constexpr double kSensorHeight = 0.75;

// A place: 12 vertical wall panels within 15 m of its centre, world frame.
std::vector<Eigen::Vector3f> place_points(std::uint64_t seed) {
  return munes::test::random_panels(seed);
}

// The place seen from (x, y) at heading yaw: levelled sensor frame.
std::vector<LevelPoint> seen_from(const std::vector<Eigen::Vector3f>& world, double x, double y,
                                  double yaw) {
  const Eigen::Isometry3f sensor =
      Eigen::Translation3f(x, y, kSensorHeight) *
      Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ());
  const Eigen::Isometry3f to_sensor = sensor.inverse();
  std::vector<LevelPoint> out;
  for (const Eigen::Vector3f& p : world) out.push_back(to_sensor * p);
  return out;
}

ScanContext context_of(std::uint64_t place, double x, double y, double yaw) {
  return make_scan_context(seen_from(place_points(place), x, y, yaw), kSensorHeight);
}

double angle_diff(double a, double b) { return std::remainder(a - b, 2 * M_PI); }

}  // namespace

TEST(ScanContext, CellsHoldTheHighestReturnAboveTheFloor) {
  // One wall 2 m high straight ahead, 5 m away: ring 5 of 20 (1 m each), the
  // sectors round azimuth 0 (the middle of the 60).
  std::vector<LevelPoint> pts;
  for (int k = 0; k <= 20; ++k) pts.emplace_back(5.5, 0.05, 0.1 * k - kSensorHeight);
  pts.emplace_back(3.0, 0.0, -2.0);  // below the floor: not counted
  const ScanContext sc = make_scan_context(pts, kSensorHeight);
  ASSERT_EQ(sc.cells.rows(), 20);
  ASSERT_EQ(sc.cells.cols(), 60);
  EXPECT_NEAR(sc.cells(5, 30), 2.0, 1e-4);
  EXPECT_EQ((sc.cells.array() > 0).count(), 1);
  EXPECT_NEAR(sc.ring_key(5), 1.0 / 60, 1e-6);
}

TEST(ScanContext, ThePlaceTurnedMatchesWithItsYaw) {
  for (const double yaw_deg : {0.0, 30.0, 97.0, -150.0}) {
    const double yaw = yaw_deg * M_PI / 180;
    const ContextMatch m = compare(context_of(1, 0, 0, yaw), context_of(1, 0, 0, 0));
    EXPECT_LT(m.distance, 0.05) << yaw_deg;
    EXPECT_LT(std::abs(angle_diff(shift_yaw(m.shift), yaw)), 7 * M_PI / 180) << yaw_deg;
  }
}

TEST(ScanContext, ANearbySpotMatchesAnotherPlaceDoesNot) {
  EXPECT_LT(compare(context_of(1, 0.25, -0.15, 0.5), context_of(1, 0, 0, 0)).distance, 0.2);
  for (std::uint64_t other = 2; other < 8; ++other)
    EXPECT_GT(compare(context_of(other, 0, 0, 0), context_of(1, 0, 0, 0)).distance, 0.2) << other;
}

namespace {

// A keyframe stream: each visit is `n` keyframes 0.5 m apart along x
// through `place`, 1 s apart.
struct Stream {
  LoopDetector detector;
  std::size_t next = 0;
  double t = 0, path = 0;
  std::vector<std::optional<LoopCandidate>> found;
  explicit Stream(LoopDetectorConfig c) : detector(c) {}
  std::vector<std::size_t> visit(std::uint64_t place, int label, int n = 8,
                                 bool in_stairwell = false) {
    std::vector<std::size_t> ids;
    for (int k = 0; k < n; ++k) {
      const std::vector<LevelPoint> pts = seen_from(place_points(place), 0.5 * k - 2, 0, 0.1 * k);
      const LoopKeyframe key{next, t,           path, label, Eigen::Vector2d(1000.0 * next, 0),
                             0.0,  in_stairwell};
      found.push_back(detector.add_and_query(
          key, {make_scan_context(pts, kSensorHeight), make_wall_image(pts, kSensorHeight)}));
      ids.push_back(next++);
      t += 1, path += 0.5;
    }
    return ids;
  }
  void walk(double seconds, double metres) { t += seconds, path += metres; }
};

bool matched_within(const std::optional<LoopCandidate>& c, const std::vector<std::size_t>& ids) {
  return c && std::find(ids.begin(), ids.end(), c->match) != ids.end();
}

}  // namespace

TEST(LoopDetector, ALookAlikeFloorIsNotClosedWithLabels) {
  for (const bool labels : {true, false}) {
    LoopDetectorConfig c;
    c.use_floor_labels = labels;
    Stream s(c);
    const auto floor1 = s.visit(1, 1);
    s.walk(60, 30);
    const auto floor2 = s.visit(1, 2);  // the same layout one storey up
    int closed_across = 0;
    for (std::size_t id : floor2) closed_across += matched_within(s.found[id], floor1);
    if (labels)
      EXPECT_EQ(closed_across, 0);
    else
      EXPECT_GT(closed_across, 4);
  }
}

TEST(LoopDetector, RecentKeyframesAreNoLoop) {
  Stream s(LoopDetectorConfig{});
  s.visit(1, 1, 20);  // 20 s and 10 m: inside the exclusion window throughout
  for (const auto& f : s.found) EXPECT_FALSE(f.has_value());
}

TEST(LoopDetector, FindsKeyframesAddedSinceTheLastFloorChange) {
  Stream s(LoopDetectorConfig{});
  s.visit(2, 1);
  s.walk(60, 30);
  s.visit(3, 2);  // another floor
  s.walk(60, 30);
  const auto back = s.visit(1, 1);  // floor 1 again, a place not seen before
  s.walk(60, 30);
  const auto again = s.visit(1, 1);  // and that place once more, no floor change since
  int closed = 0;
  for (std::size_t id : again) closed += matched_within(s.found[id], back);
  EXPECT_GE(closed, 6);
  for (std::size_t id : back) EXPECT_FALSE(s.found[id].has_value());
}

TEST(LoopDetector, AStairwellsLandingIsNeitherAScanContextQueryNorMatch) {
  // Two stairwells of one design on one floor, the estimates far apart: their
  // landings look the same, so Scan Context would join them.
  for (const bool labels : {true, false}) {
    LoopDetectorConfig c;
    c.use_floor_labels = labels;
    Stream s(c);
    const auto first = s.visit(1, 1, 8, true);
    s.walk(60, 30);
    const auto second = s.visit(1, 1, 8, true);
    int landing_to_landing = 0;
    for (std::size_t id : second) landing_to_landing += matched_within(s.found[id], first);
    if (!labels) {  // the ablation knows no floors, nor stairwells
      EXPECT_GT(landing_to_landing, 4);
      continue;
    }
    EXPECT_EQ(landing_to_landing, 0);
    s.walk(60, 30);
    const auto floor = s.visit(1, 1);  // the floor by a stairwell's door
    for (std::size_t id : floor) EXPECT_FALSE(s.found[id].has_value());
    s.walk(60, 30);
    const auto landing = s.visit(1, 1, 8, true);
    for (std::size_t id : landing) EXPECT_FALSE(s.found[id].has_value());
    s.walk(60, 30);
    const auto again = s.visit(1, 1);  // the floor's keyframes still match each other
    int closed = 0;
    for (std::size_t id : again) closed += matched_within(s.found[id], floor);
    EXPECT_GE(closed, 6);
  }
}

TEST(LoopDetector, AStairwellsLandingIsFoundByPosition) {
  LoopDetectorConfig c;
  c.use_positions = true;
  LoopDetector d(c);
  const std::vector<LevelPoint> pts = seen_from(place_points(1), 0, 0, 0);
  const LoopDescriptor seen{make_scan_context(pts, kSensorHeight),
                            make_wall_image(pts, kSensorHeight)};
  const LoopKeyframe first{0, 0.0, 0.0, 1, Eigen::Vector2d(5, 5), 0.0, true};
  const LoopKeyframe again{1, 60.0, 30.0, 1, Eigen::Vector2d(5.1, 5), 0.0, true};
  EXPECT_TRUE(d.searches(again));
  EXPECT_FALSE(d.add_and_query(first, seen).has_value());
  const std::optional<LoopCandidate> found = d.add_and_query(again, seen);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->match, 0u);
  EXPECT_EQ(found->source, CandidateSource::kPosition);
  // Without positions the landing is not searched at all.
  c.use_positions = false;
  EXPECT_FALSE(LoopDetector(c).searches(again));
}
