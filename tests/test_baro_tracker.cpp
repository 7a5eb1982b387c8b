// Floor tracker scenarios on synthetic recordings (noise 2.5 Pa, drift
// 1 hPa/h, pressurised stairwells, door transients).
#include <gtest/gtest.h>

#include "baro_synthetic.hpp"
#include "munes/baro/baro_pipeline.hpp"
#include "munes/core/error.hpp"

using namespace munes;
using namespace munes::baro;
using munes::test::SyntheticRecording;

namespace {

constexpr double kStorey = 3.64;  // the paper's building 1

BaroResult run(const SyntheticRecording& rec, FloorMethod method = FloorMethod::kPlateau,
               const FloorTable& known = {}, int start_floor = 0) {
  BaroOptions o;
  o.method = method;
  o.known_floors = known;
  o.start_floor = start_floor;
  return process_pressure(rec.pressure(), o);
}

const FloorEntry* floor_of(const FloorTrack& track, int index) {
  for (const FloorEntry& f : track.floors)
    if (f.index == index) return &f;
  return nullptr;
}

class BothMethods : public ::testing::TestWithParam<FloorMethod> {};

}  // namespace

TEST_P(BothMethods, StairsDownOneStoreyIsOneStairsTransition) {
  SyntheticRecording rec;
  rec.hold(30).stairs(-kStorey, 15).hold(30);
  const FloorTrack track = run(rec, GetParam()).track;
  ASSERT_EQ(track.transitions.size(), 1u);
  const Transition& t = track.transitions[0];
  EXPECT_EQ(t.from_floor, 0);
  EXPECT_EQ(t.to_floor, -1);  // below the start: negative, not truncated to 0
  EXPECT_EQ(t.kind, TransitionKind::kStairs);
  // The threshold method measures dz between the still samples next to the
  // crossing, which may lie inside the pressurised stairwell.
  if (GetParam() == FloorMethod::kPlateau) EXPECT_NEAR(t.dz_m, -kStorey, 0.15);
  EXPECT_GT(t.t_start, 27.0);  // door into the stairwell at 30 s, out at 49 s
  EXPECT_LT(t.t_end, 55.0);
  EXPECT_EQ(track.final_floor, -1);
}

TEST_P(BothMethods, ElevatorUpOneStoreyIsOneElevatorTransition) {
  SyntheticRecording rec;
  rec.hold(30).elevator(kStorey, 1.0, 1.0).hold(30);
  const FloorTrack track = run(rec, GetParam()).track;
  ASSERT_EQ(track.transitions.size(), 1u);
  EXPECT_EQ(track.transitions[0].from_floor, 0);
  EXPECT_EQ(track.transitions[0].to_floor, 1);
  EXPECT_EQ(track.transitions[0].kind, TransitionKind::kElevator);
  EXPECT_NEAR(track.transitions[0].dz_m, kStorey, 0.15);
  EXPECT_EQ(track.final_floor, 1);
}

TEST_P(BothMethods, TenMinutesOnOneFloorWithDriftAndDoorsChangeNothing) {
  SyntheticRecording rec;
  for (int minute = 0; minute < 10; ++minute) rec.hold(50).door_event();
  const FloorTrack track = run(rec, GetParam()).track;
  EXPECT_TRUE(track.transitions.empty());
  EXPECT_EQ(track.final_floor, 0);
  for (int label : track.floor_per_sample) ASSERT_EQ(label, 0);
}

TEST_P(BothMethods, MultiStoreyElevatorRideIsOneTransition) {
  SyntheticRecording rec;
  rec.hold(20).elevator(4 * kStorey, 1.0, 1.0).hold(20);
  const FloorTrack track = run(rec, GetParam()).track;
  ASSERT_EQ(track.transitions.size(), 1u);
  EXPECT_EQ(track.transitions[0].from_floor, 0);
  EXPECT_EQ(track.transitions[0].to_floor, 4);
  EXPECT_EQ(track.transitions[0].kind, TransitionKind::kElevator);
  EXPECT_NEAR(track.transitions[0].dz_m, 4 * kStorey, 0.15);
}

INSTANTIATE_TEST_SUITE_P(Baro, BothMethods,
                         ::testing::Values(FloorMethod::kThreshold, FloorMethod::kPlateau),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(PlateauTracker, BasementTwoStoreysDown) {
  SyntheticRecording rec;
  rec.hold(20).elevator(-2 * kStorey, 1.5, 1.0).hold(20).stairs(kStorey, 14).hold(20);
  const FloorTrack track = run(rec).track;
  ASSERT_EQ(track.transitions.size(), 2u);
  EXPECT_EQ(track.transitions[0].to_floor, -2);
  EXPECT_EQ(track.transitions[0].kind, TransitionKind::kElevator);
  EXPECT_EQ(track.transitions[1].from_floor, -2);
  EXPECT_EQ(track.transitions[1].to_floor, -1);
  EXPECT_EQ(track.transitions[1].kind, TransitionKind::kStairs);
  ASSERT_NE(floor_of(track, -2), nullptr);
  EXPECT_NEAR(floor_of(track, -2)->altitude_m, -2 * kStorey, 0.15);
  EXPECT_EQ(track.final_floor, -1);
}

TEST(PlateauTracker, RevisitedFloorsKeepTheirIndexDespiteHalfAnHourOfDrift) {
  // 40 minutes at 1 hPa/h is 5.5 m of drift, more than a storey.
  SyntheticRecording rec;
  rec.hold(600).stairs(kStorey, 15).hold(900).elevator(-kStorey).hold(300);
  rec.elevator(2 * kStorey).hold(300).stairs(-2 * kStorey, 30).hold(300);
  const FloorTrack track = run(rec).track;
  std::vector<int> visited{track.start_floor};
  for (const Transition& t : track.transitions) visited.push_back(t.to_floor);
  EXPECT_EQ(visited, (std::vector<int>{0, 1, 0, 2, 0}));
  EXPECT_EQ(track.floors.size(), 3u);
  ASSERT_NE(floor_of(track, 2), nullptr);
  EXPECT_NEAR(floor_of(track, 2)->altitude_m, 2 * kStorey, 0.3);
}

TEST(ThresholdTracker, DriftOfHalfAnHourMovesTheFloorWithoutAnyMovement) {
  // The paper's rule has no re-anchoring: this is why plateau is the default.
  SyntheticRecording rec;
  rec.hold(1800);
  EXPECT_NE(run(rec, FloorMethod::kThreshold).track.final_floor, 0);
  EXPECT_EQ(run(rec, FloorMethod::kPlateau).track.final_floor, 0);
}

TEST(PlateauTracker, KnownFloorTableLabelsATallLobbyRight) {
  // Storeys of 6.0 m (lobby) then 3.5 m: counting 3.64 m storeys gets floor 4.
  const FloorTable known({{1, 0.0, 0, true}, {2, 6.0, 0, true}, {3, 9.5, 0, true}});
  SyntheticRecording rec;
  rec.hold(20).elevator(9.5).hold(20);
  EXPECT_EQ(run(rec, FloorMethod::kPlateau, {}, 1).track.final_floor, 4);
  const FloorTrack track = run(rec, FloorMethod::kPlateau, known, 1).track;
  EXPECT_EQ(track.final_floor, 3);
  EXPECT_EQ(track.floors.size(), 3u);  // nothing added
}

TEST(PlateauTracker, FloorsAreAddedOnlyWhereNoneFits) {
  const FloorTable known({{1, 0.0, 0, true}, {2, 6.0, 0, true}, {3, 9.5, 0, true}});
  SyntheticRecording rec;
  rec.hold(20).elevator(13.0).hold(20).elevator(-7.0).hold(20);
  const FloorTrack track = run(rec, FloorMethod::kPlateau, known, 1).track;
  ASSERT_EQ(track.transitions.size(), 2u);
  EXPECT_EQ(track.transitions[0].to_floor, 4);  // 3.5 m above floor 3: new
  EXPECT_EQ(track.transitions[1].to_floor, 2);  // 6.0 m: the known floor 2
  ASSERT_EQ(track.floors.size(), 4u);
  EXPECT_FALSE(floor_of(track, 4)->known);
  EXPECT_NEAR(floor_of(track, 4)->altitude_m, 13.0, 0.15);
}

namespace {
// Scans at 10 Hz over [t0, t1) that all show the same cues.
std::vector<transit::ScanCue> scans(double t0, double t1, double msd_m2, double extent_m,
                                    double change_m) {
  std::vector<transit::ScanCue> out;
  for (double t = t0; t < t1; t += 0.1) out.push_back({t, msd_m2, extent_m, change_m});
  return out;
}
}  // namespace

TEST(Transitions, TheLidarCuesOutweighTheVerticalSpeedWhenTheyAgree) {
  SyntheticRecording rec;
  rec.hold(20).stairs(kStorey, 15).hold(20);  // a slow climb: 0.24 m/s
  BaroOptions o;
  const auto samples = rec.pressure();
  const Transition alone = process_pressure(samples, o).track.transitions.at(0);
  ASSERT_EQ(alone.kind, TransitionKind::kStairs);
  ASSERT_EQ(alone.kind_cues.size(), 1u);
  EXPECT_TRUE(alone.kind_cues_against.empty());
  // A closed car around the robot: close, small on every side, unchanging.
  o.scan_cues = scans(15.0, 50.0, 0.8, 0.9, 0.005);
  const Transition car = process_pressure(samples, o).track.transitions.at(0);
  EXPECT_EQ(car.kind, TransitionKind::kElevator);
  EXPECT_EQ(car.kind_cues.size(), 4u);
  EXPECT_EQ(car.kind_cues_against, std::vector<std::string>{"vertical_speed_mps"});
  EXPECT_LT(car.kind_confidence, 0.9);  // the speed disagreed
  // A narrow stairwell: close returns, but one direction looks along the
  // flights and the scene changes as the robot climbs.
  o.scan_cues = scans(15.0, 50.0, 1.8, 3.0, 0.2);
  const Transition well = process_pressure(samples, o).track.transitions.at(0);
  EXPECT_EQ(well.kind, TransitionKind::kStairs);
  EXPECT_EQ(well.kind_cues_against, std::vector<std::string>{"close_returns_share"});
  // Scans elsewhere say nothing about this change.
  o.scan_cues = scans(100.0, 110.0, 0.8, 0.9, 0.005);
  EXPECT_EQ(process_pressure(samples, o).track.transitions.at(0).kind_cues.size(), 1u);
}

TEST(PlateauTracker, KnownTableWithoutTheStartFloorIsAnInputError) {
  const FloorTable known({{1, 0.0, 0, true}});
  EXPECT_THROW(make_floor_tracker(FloorMethod::kPlateau, {}, known, 0), InputError);
}

TEST(PlateauTracker, TenSeedsOfStairsAndElevatorEachGiveOneRightTransition) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    munes::test::SyntheticEffects fx;
    fx.seed = seed;
    SyntheticRecording stairs(fx), lift(fx);
    stairs.hold(20).stairs(kStorey, 12.0 + seed).hold(20);
    lift.hold(20).elevator(-kStorey).hold(20);
    const FloorTrack s = run(stairs).track, e = run(lift).track;
    ASSERT_EQ(s.transitions.size(), 1u) << "seed " << seed;
    ASSERT_EQ(e.transitions.size(), 1u) << "seed " << seed;
    EXPECT_EQ(s.transitions[0].kind, TransitionKind::kStairs) << "seed " << seed;
    EXPECT_EQ(e.transitions[0].kind, TransitionKind::kElevator) << "seed " << seed;
    EXPECT_NEAR(s.transitions[0].dz_m, kStorey, 0.15) << "seed " << seed;
    EXPECT_NEAR(e.transitions[0].dz_m, -kStorey, 0.15) << "seed " << seed;
  }
}

// A phone log (issue 21, case 2): 100 Hz, filtered noise that wanders a few
// Pa over seconds with 0.1 Pa from sample to sample, standing still first,
// then stairs (+5 m in 20 s), 50 s on that floor, then a fast elevator
// (+13 m), then walking on.
TEST(PlateauTracker, PhoneLogStairsThenElevatorAreTwoTransitionsWithAFloorBetween) {
  munes::test::SyntheticEffects fx;
  fx.noise_pa = 0.0;
  fx.wander_pa = 2.0;  // about 0.17 m
  fx.wander_tau_s = 3.0;
  fx.stairwell_offset_pa = 0.0;
  fx.door_transient_pa = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    fx.seed = seed;
    SyntheticRecording rec(fx);
    rec.hold(25).stairs(5.0, 16).hold(50).elevator(13.0, 1.5, 1.0).hold(40);
    const FloorTrack track = run(rec).track;
    ASSERT_EQ(track.transitions.size(), 2u) << "seed " << seed;
    const Transition& stairs = track.transitions[0];
    const Transition& lift = track.transitions[1];
    EXPECT_EQ(stairs.kind, TransitionKind::kStairs) << "seed " << seed;
    EXPECT_EQ(lift.kind, TransitionKind::kElevator) << "seed " << seed;
    // The wander leaves each level about 0.1 m uncertain (0.37 m worst of 5).
    EXPECT_NEAR(stairs.dz_m, 5.0, 0.5) << "seed " << seed;
    EXPECT_NEAR(lift.dz_m, 13.0, 0.5) << "seed " << seed;
    // The climb starts after the 25 s standing still, and a floor lies between.
    EXPECT_GT(stairs.t_start, 20.0) << "seed " << seed;
    EXPECT_LT(stairs.t_end, 52.0) << "seed " << seed;
    EXPECT_GT(lift.t_start, stairs.t_end + 30.0) << "seed " << seed;
    EXPECT_EQ(stairs.to_floor, lift.from_floor);
  }
}
