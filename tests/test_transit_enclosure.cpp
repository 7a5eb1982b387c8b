#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "munes/io/pcd.hpp"
#include "munes/sim/simulate.hpp"
#include "munes/transit/enclosure.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"

using namespace munes;

TEST(Enclosure, RealSmallRoomIsNotAnElevator) {
  // A real VLP-16 scan of a small room (median range 1.7 m).
  const Scan room = io::read_pcd_scan(std::string(MUNES_REAL_DATA_DIR) + "/lidar/vlp16-room.pcd");
  const double msd = transit::mean_squared_distance(room);
  EXPECT_GT(msd, transit::EnclosureConfig{}.enter_threshold_m2) << "msd " << msd;
  RecordProperty("room_msd_m2", std::to_string(msd));
  // Even if the robot stood there for a minute, no ride is detected.
  transit::EnclosureDetector det;
  for (int k = 0; k < 600; ++k) det.add(0.1 * k, msd);
  det.finish();
  EXPECT_TRUE(det.intervals().empty());
}

TEST(Enclosure, HysteresisAndMinimumDuration) {
  transit::EnclosureDetector det;
  double t = 0;
  auto feed = [&](double seconds, double msd) {
    for (double end = t + seconds; t < end - 1e-9; t += 0.1) det.add(t, msd);
  };
  feed(10, 20.0);  // corridor
  feed(2, 1.0);    // a doorway-sized enclosure, too short
  feed(5, 20.0);
  feed(12, 1.1);   // the ride
  feed(0.2, 9.0);  // one flicker above the exit threshold: still inside
  feed(6, 1.2);
  feed(10, 25.0);  // doors open, walk out
  det.finish();
  ASSERT_EQ(det.intervals().size(), 1u);
  EXPECT_NEAR(det.intervals()[0].t_start, 17.0, 0.11);
  EXPECT_NEAR(det.intervals()[0].t_end, 35.2, 0.11);
  EXPECT_NEAR(det.intervals()[0].mean_squared_distance, 1.14, 0.05);
}

TEST(Enclosure, SimulatedRideIsFoundAndCoversTheCarMotion) {
  const sim::BuildingSpec spec = sim::building_preset("building1");
  sim::SimulationConfig cfg;
  cfg.scenario = "elevator";
  cfg.seed = 2;
  cfg.lidar.azimuth_step_deg = 1.0;  // coarser: the mean is what matters
  transit::EnclosureDetector det;
  sim::SimulationSink sink;
  sink.on_scan = [&](const Scan& s) { det.add(s); };
  const sim::SimulationResult r = sim::simulate(spec, cfg, sink);
  det.finish();
  ASSERT_EQ(det.intervals().size(), 1u);
  const auto& ride = det.intervals()[0];
  // The car moves only while the detector says "inside".
  const auto& tl = r.motion.elevators.at(0);
  const double fz1 = spec.floor_z(1), fz2 = spec.floor_z(2);
  bool moving_seen = false;
  for (double t = 0; t < r.motion.duration; t += 0.05) {
    const double z = tl.car_z(t);
    const bool moving = z > fz1 + 0.01 && z < fz2 - 0.01;
    const double stamp = r.epoch + t;
    if (moving) {
      moving_seen = true;
      EXPECT_GE(stamp, ride.t_start);
      EXPECT_LE(stamp, ride.t_end);
    }
  }
  EXPECT_TRUE(moving_seen);
  EXPECT_LT(ride.mean_squared_distance, 2.0);
  RecordProperty("ride_msd_m2", std::to_string(ride.mean_squared_distance));
}

TEST(Enclosure, BaroCommandUsesTheScansOfABag) {
  const std::string out = (munes::test::scratch_dir("baro_lidar") / "run").string();
  std::filesystem::remove_all(out);
  auto r = munes::test::run_cli(
      "simulate --scenario tour --building building1 --seed 3 "
      "--azimuth-step 2 -q --out " +
      out);
  ASSERT_EQ(r.code, 0) << r.out;
  r = munes::test::run_cli("baro --bag " + out + "/run.bag --start-floor 1 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["transitions"].size(), 2u) << r.out;
  EXPECT_EQ(j["transitions"][0]["kind"], "stairs");
  EXPECT_EQ(j["transitions"][1]["kind"], "elevator");
  EXPECT_EQ(j["final_floor"], 1);
}
