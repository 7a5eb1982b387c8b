// The barometer pipeline on simulated recordings with the realistic pressure
// effects on (weather drift, stairwell pressurisation, shaft stack effect,
// door transients, correlated noise).
#include <gtest/gtest.h>

#include "munes/baro/baro_pipeline.hpp"
#include "munes/eval/baro_sim.hpp"
#include "munes/sim/simulate.hpp"

using namespace munes;

namespace {

baro::BaroResult track(const sim::BuildingSpec& spec, const sim::BuildingGeometry& geo,
                       const sim::Motion& m, std::uint64_t seed) {
  const auto samples = sim::simulate_barometer(
      {}, sim::barometer_input(spec, geo, m, sim::SimulationConfig{}.mount), 0, m.duration, seed);
  baro::BaroOptions opt;
  opt.start_floor = m.segments.front().floor;
  return baro::process_pressure(samples, opt);
}

}  // namespace

TEST(BaroSim, StairsAndElevatorGiveOneTransitionOfTheRightKind) {
  const sim::BuildingSpec spec = sim::building_preset("building1");
  const sim::BuildingGeometry geo = sim::build_geometry(spec);
  for (const char* scenario : {"stairs", "elevator"}) {
    for (std::uint64_t seed : {3u, 7u}) {
      const sim::Motion m = sim::plan_scenario(spec, geo, scenario, seed);
      const baro::BaroResult r = track(spec, geo, m, seed);
      ASSERT_EQ(r.track.transitions.size(), 1u) << scenario << " seed " << seed;
      const auto& t = r.track.transitions[0];
      const auto& truth = m.segments.at(1);
      EXPECT_EQ(t.from_floor, truth.from_floor);
      EXPECT_EQ(t.to_floor, truth.to_floor);
      EXPECT_EQ(baro::to_string(t.kind), std::string(scenario));
      EXPECT_NEAR(std::abs(t.dz_m), spec.floor_height, 0.35);
      EXPECT_EQ(r.track.final_floor, m.segments.back().floor);
    }
  }
}

TEST(BaroSim, TenMinutesOnOneFloorWithWeatherDriftGiveNoFloorChange) {
  const sim::BuildingSpec spec = sim::building_preset("building1");
  const sim::BuildingGeometry geo = sim::build_geometry(spec);
  for (std::uint64_t seed : {1u, 2u}) {
    const sim::Motion m = sim::plan_scenario(spec, geo, "same-floor", seed, 600.0);
    ASSERT_NEAR(m.duration, 600.0, 1e-6);
    const baro::BaroResult r = track(spec, geo, m, seed);
    EXPECT_TRUE(r.track.transitions.empty()) << r.track.transitions.size() << " changes";
    EXPECT_EQ(r.track.final_floor, m.segments.front().floor);
  }
}

TEST(BaroSim, BasementAndMultiStoreyElevatorRide) {
  // campus: from the basement (-1) to floor 2 in one ride of E0, then down
  // to the basement by stairs one storey at a time.
  const sim::BuildingSpec spec = sim::building_preset("campus");
  const sim::BuildingGeometry geo = sim::build_geometry(spec);
  sim::MotionBuilder mb(spec, geo, {}, -1, geo.stairwells[0].outside_door(3.0), 0);
  mb.pause(30);
  ASSERT_TRUE(mb.ride_elevator(0, 2));
  mb.pause(30);
  ASSERT_TRUE(mb.take_stairs(0, 1));
  mb.pause(25);
  ASSERT_TRUE(mb.take_stairs(0, 0));
  mb.pause(25);
  ASSERT_TRUE(mb.take_stairs(0, -1));
  mb.pause(30);
  mb.finish();
  sim::Motion m;
  m.base = mb.base_trajectory();
  m.segments = mb.segments();
  m.elevators = mb.elevators();
  m.door_events = mb.door_events();
  m.duration = mb.time();
  const baro::BaroResult r = track(spec, geo, m, 11);
  ASSERT_EQ(r.track.transitions.size(), 4u);
  EXPECT_EQ(r.track.transitions[0].from_floor, -1);
  EXPECT_EQ(r.track.transitions[0].to_floor, 2);  // three storeys in one ride
  EXPECT_EQ(baro::to_string(r.track.transitions[0].kind), std::string("elevator"));
  EXPECT_NEAR(r.track.transitions[0].dz_m, 3 * spec.floor_height, 0.4);
  EXPECT_EQ(r.track.transitions[3].to_floor, -1);  // the basement again, not 0
  EXPECT_EQ(r.track.final_floor, -1);
}

TEST(BaroSim, EvaluationMeetsTheTargets) {
  eval::BaroSimOptions o;
  o.seeds = 4;
  o.methods = {baro::FloorMethod::kPlateau};
  const auto rows = eval::evaluate_baro_sim(o);
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& row : rows) {
    EXPECT_EQ(row.false_floor_changes, 0) << row.scenario;
    EXPECT_DOUBLE_EQ(row.precision(), 1.0) << row.scenario;
    EXPECT_DOUBLE_EQ(row.recall(), 1.0) << row.scenario;
    if (row.dz_error_stairs.n) EXPECT_LT(row.dz_error_stairs.mean, 0.2) << row.scenario;
    if (row.dz_error_elevator.n) EXPECT_LT(row.dz_error_elevator.mean, 0.2) << row.scenario;
  }
}
