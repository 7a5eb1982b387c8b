// Stairs or elevator from several cues (munes::transit): the per-scan cues on
// a real VLP-16 scan with exact answers under rotation and translation, and
// whole simulated runs through the tightest stairwell and car of
// tests/data/narrow-lift.yaml.
#include <gtest/gtest.h>

#include <cmath>

#include "munes/eval/transition_kinds.hpp"
#include "munes/io/pcd.hpp"
#include "munes/transit/kind_classifier.hpp"
#include "munes/transit/scan_cues.hpp"

using namespace munes;

namespace {

Scan real_room() {
  return io::read_pcd_scan(std::string(MUNES_REAL_DATA_DIR) + "/lidar/vlp16-room.pcd");
}

Scan moved(const Scan& scan, const Eigen::Isometry3d& T, double stamp) {
  Scan out = scan;
  out.stamp = stamp;
  for (PointXYZIRT& p : out.points) {
    const Eigen::Vector3d q = T * Eigen::Vector3d(p.x, p.y, p.z);
    p.x = static_cast<float>(q.x()), p.y = static_cast<float>(q.y()),
    p.z = static_cast<float>(q.z());
  }
  return out;
}

}  // namespace

TEST(ScanCues, ARealRoomIsNoCarOnEverySide) {
  const double extent = transit::enclosure_extent(real_room());
  // The room's median range is 1.7 m; some direction reaches further than any car.
  EXPECT_GT(extent, transit::KindCueParams{}.car_max_extent_m) << "extent " << extent;
  RecordProperty("room_extent_m", std::to_string(extent));
}

TEST(ScanCues, TheSceneChangeIgnoresTurningAndSeesMoving) {
  const Scan room = real_room();
  transit::ScanCueTracker tracker;
  EXPECT_TRUE(std::isnan(tracker.add(moved(room, Eigen::Isometry3d::Identity(), 0.0)).change_m));
  // Turning on the spot: the same ranges at other azimuths.
  const Eigen::Isometry3d turned(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(tracker.add(moved(room, turned, 1.0)).change_m, 0.0, 1e-6);
  // Half a metre of walking changes the ranges by decimetres.
  const Eigen::Isometry3d walked(Eigen::Translation3d(0.5, 0.0, 0.0));
  const double change = tracker.add(moved(room, walked, 2.0)).change_m;
  EXPECT_GT(change, 3 * transit::KindCueParams{}.still_scene_change_m) << "change " << change;
}

TEST(KindClassifier, AllCuesAgreeingGiveFullConfidence) {
  const transit::KindDecision d = transit::decide_kind(
      {transit::vertical_speed_cue(1.0), {"small_enclosure_share", 1.0, 1.0, 1.0}});
  EXPECT_EQ(d.kind, transit::TransitionKind::kElevator);
  EXPECT_DOUBLE_EQ(d.confidence, 1.0);
  EXPECT_TRUE(d.against.empty());
  EXPECT_EQ(transit::decide_kind({}).confidence, 0.0);
}

// The whole path of `munes baro --bag`, on a 1.0 m flight and a 1.1 x 1.4 m car.
TEST(TransitionKinds, NarrowStairwellIsStairsAndSmallCarIsElevator) {
  eval::TransitionKindsOptions o;
  o.buildings = {std::string(MUNES_SOURCE_DIR) + "/tests/data/narrow-lift.yaml"};
  o.seeds = 2;
  o.azimuth_step_deg = 1.0;  // coarser for speed: the cues are shares and medians
  const eval::TransitionKindsResult r = eval::evaluate_transition_kinds(o);
  ASSERT_EQ(r.trials.size(), 4u);
  for (const eval::KindTrial& t : r.trials) {
    SCOPED_TRACE(t.scenario + " seed " + std::to_string(t.seed));
    ASSERT_TRUE(t.found_with_lidar);
    EXPECT_TRUE(t.right_with_lidar());
    EXPECT_TRUE(t.right_without());
    EXPECT_GT(t.with_lidar.kind_confidence, 0.5);
    EXPECT_TRUE(t.with_lidar.kind_cues_against.empty());
    ASSERT_EQ(t.with_lidar.kind_cues.size(), 4u);
  }
}
