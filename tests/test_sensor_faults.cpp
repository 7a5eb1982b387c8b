// Sensor faults (sim/faults.hpp) on simulated runs that cross floors: the
// floors and the map still come out right against the simulator's ground
// truth, or the run says clearly why not.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "munes/baro/baro_pipeline.hpp"
#include "munes/core/error.hpp"
#include "munes/eval/mapping_evaluation.hpp"
#include "munes/io/bag.hpp"
#include "munes/mapping/mapper.hpp"
#include "munes/sim/faults.hpp"
#include "munes/sim/simulate.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"

using namespace munes;
namespace fs = std::filesystem;

namespace {

const fs::path& work_dir() { return test::scratch_dir("test_sensor_faults"); }

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

// ---------------------------------------------------------------------------
// The barometer's faults, on the motion of a run (no LiDAR needed).

struct BaroCase {
  sim::BuildingSpec spec;
  sim::BuildingGeometry geo;
  sim::Motion motion;
  std::uint64_t seed = 0;
  std::vector<sim::MotionSegment> changes() const {
    std::vector<sim::MotionSegment> out;
    for (const sim::MotionSegment& s : motion.segments)
      if (s.kind != "floor") out.push_back(s);
    return out;
  }
  const sim::MotionSegment& change(const std::string& kind) const {
    for (const sim::MotionSegment& s : motion.segments)
      if (s.kind == kind) return s;
    throw std::runtime_error("no " + kind + " in the run");
  }
};

// building1's tour: floor 1, up the stairs to 2, down in the elevator to 1.
const BaroCase& tour(const std::string& building = "building1", std::uint64_t seed = 1) {
  static std::map<std::pair<std::string, std::uint64_t>, BaroCase> cache;
  auto [it, fresh] = cache.try_emplace({building, seed});
  if (fresh) {
    it->second.spec = sim::building_preset(building);
    it->second.geo = sim::build_geometry(it->second.spec);
    it->second.motion = sim::plan_scenario(it->second.spec, it->second.geo, "tour", seed);
    it->second.seed = seed;
  }
  return it->second;
}

struct BaroOutcome {
  baro::BaroResult result;
  std::string error;  ///< the InputError, when the pipeline refused
  // Checks against the truth.
  bool floors_right = false;
  std::size_t found = 0, truth = 0;
  double max_floor_error_m = NAN;  ///< largest |tracked - true| floor altitude
  double max_time_error_s = NAN;   ///< largest |tracked - true| transition middle
};

BaroOutcome run_baro(const BaroCase& c, const std::vector<std::string>& faults) {
  sim::SimulationConfig cfg;
  cfg.seed = c.seed;
  cfg.faults = sim::parse_faults(faults);
  std::vector<PressureSample> samples = sim::barometer_stream(c.spec, c.geo, c.motion, cfg);
  BaroOutcome out;
  baro::BaroOptions opt;
  opt.start_floor = c.motion.segments.front().floor;
  try {
    out.result = baro::process_pressure(samples, opt);
  } catch (const InputError& e) {
    out.error = e.what();
    return out;
  }
  const auto truth = c.changes();
  const auto& found = out.result.track.transitions;
  out.found = found.size();
  out.truth = truth.size();
  out.floors_right = found.size() == truth.size() &&
                     out.result.track.final_floor == c.motion.segments.back().floor;
  out.max_time_error_s = 0;
  for (std::size_t i = 0; out.floors_right && i < truth.size(); ++i) {
    out.floors_right = found[i].from_floor == truth[i].from_floor &&
                       found[i].to_floor == truth[i].to_floor &&
                       baro::to_string(found[i].kind) == truth[i].kind;
    out.max_time_error_s =
        std::max(out.max_time_error_s, std::abs(0.5 * (found[i].t_start + found[i].t_end) -
                                                0.5 * (truth[i].t_start + truth[i].t_end)));
  }
  const double z0 = c.spec.floor_z(opt.start_floor);
  out.max_floor_error_m = 0;
  for (const baro::FloorEntry& f : out.result.track.floors)
    out.max_floor_error_m =
        std::max(out.max_floor_error_m, std::abs(f.altitude_m - (c.spec.floor_z(f.index) - z0)));
  return out;
}

std::string describe(const BaroOutcome& o) {
  if (!o.error.empty()) return "error: " + o.error;
  std::string s = std::to_string(o.found) + " of " + std::to_string(o.truth) +
                  " transitions, floor error " + std::to_string(o.max_floor_error_m) +
                  " m; samples " + o.result.samples.summary();
  for (const auto& t : o.result.track.transitions)
    s += "\n  " + std::to_string(t.from_floor) + "->" + std::to_string(t.to_floor) + " " +
         baro::to_string(t.kind) + " dz " + std::to_string(t.dz_m) + " at " +
         std::to_string(t.t_start) + ".." + std::to_string(t.t_end);
  return s;
}

// The clean run: the figure every fault is held against.
TEST(BaroFaults, TheCleanTourHasItsFloorsRight) {
  const BaroOutcome o = run_baro(tour(), {});
  ASSERT_TRUE(o.error.empty()) << o.error;
  EXPECT_TRUE(o.floors_right) << describe(o);
  EXPECT_LT(o.max_floor_error_m, 0.2) << describe(o);
  EXPECT_EQ(o.result.samples.rejected(), 0u) << describe(o);
}

// 30 s without samples across each floor change: the plateaus either side
// still give the change, its height and the floors, and the change is said
// to lie in the gap (its kind is then the LiDAR's to tell: the barometer saw
// no speed; LidarFaults below).
TEST(BaroFaults, ThirtySecondsOfDropoutAcrossAFloorChange) {
  for (const char* kind : {"stairs", "elevator"}) {
    const sim::MotionSegment& s = tour().change(kind);
    const double t0 = s.t_start - 5;
    const BaroOutcome o =
        run_baro(tour(), {"baro-dropout:" + std::to_string(t0) + ":" + std::to_string(t0 + 30)});
    ASSERT_TRUE(o.error.empty()) << o.error;
    ASSERT_EQ(o.found, o.truth) << kind << ": " << describe(o);
    const auto truth = tour().changes();
    for (std::size_t i = 0; i < truth.size(); ++i) {
      EXPECT_EQ(o.result.track.transitions[i].from_floor, truth[i].from_floor) << describe(o);
      EXPECT_EQ(o.result.track.transitions[i].to_floor, truth[i].to_floor) << describe(o);
    }
    EXPECT_EQ(o.result.track.final_floor, 1);
    EXPECT_LT(o.max_floor_error_m, 0.3) << kind << ": " << describe(o);
    if (std::string(kind) == "elevator") {  // the whole ride is in the gap
      ASSERT_EQ(o.result.samples.events.size(), 1u) << describe(o);
      EXPECT_NE(o.result.samples.events[0].find("happened in a 30.0 s gap"), std::string::npos)
          << o.result.samples.events[0];
    }
  }
}

// A four-storey ride with all of the car's motion inside a dropout: no
// sample sees the car move, only the altitude a storey apart on each side.
TEST(BaroFaults, ARideWhollyInsideADropoutIsFoundAndSaidToBeThere) {
  BaroCase c;
  c.spec = sim::building_preset("tower5");
  c.geo = sim::build_geometry(c.spec);
  c.motion =
      sim::plan_route(c.spec, c.geo,
                      sim::parse_route_yaml("start: {floor: 1, x: 8.0, y: 8.0, yaw_deg: 180}\n"
                                            "steps:\n"
                                            "  - pause: 3\n"
                                            "  - elevator: {to: 5, via: E0}\n"
                                            "  - pause: 15\n"));
  c.seed = 4;
  const sim::MotionSegment& ride = c.change("elevator");
  // The segment holds the wait and the doors too: a dropout from its start to
  // 7 s before its end covers the car's motion.
  const double t0 = ride.t_start - 1, t1 = ride.t_end - 7;
  const BaroOutcome o =
      run_baro(c, {"baro-dropout:" + std::to_string(t0) + ":" + std::to_string(t1)});
  ASSERT_TRUE(o.error.empty()) << o.error;
  ASSERT_EQ(o.found, 1u) << describe(o);
  EXPECT_EQ(o.result.track.transitions[0].from_floor, 1) << describe(o);
  EXPECT_EQ(o.result.track.transitions[0].to_floor, 5) << describe(o);
  EXPECT_EQ(o.result.track.final_floor, 5);
  EXPECT_LT(o.max_floor_error_m, 0.3) << describe(o);
  ASSERT_EQ(o.result.samples.events.size(), 1u) << describe(o);
  EXPECT_NE(o.result.samples.events[0].find("happened in a"), std::string::npos)
      << o.result.samples.events[0];
}

TEST(BaroFaults, NoBarometerAtAllIsRefusedWithTheReason) {
  const BaroOutcome o = run_baro(tour(), {"baro-none"});
  EXPECT_NE(o.error.find("fewer than two usable pressure samples"), std::string::npos) << o.error;
}

// 3 hPa/h is three times the weather's usual drift: 0.007 m/s of apparent
// vertical speed, 1.9 m over the tour, either way.
TEST(BaroFaults, AWeatherFrontOfThreeHectopascalsAnHour) {
  for (const char* front : {"baro-front:3", "baro-front:-3"}) {
    const BaroOutcome o = run_baro(tour(), {front});
    ASSERT_TRUE(o.error.empty()) << o.error;
    EXPECT_TRUE(o.floors_right) << front << ": " << describe(o);
    EXPECT_LT(o.max_floor_error_m, 0.3) << front << ": " << describe(o);
  }
}

// A stuck sensor repeats one reading exactly while the robot climbs: the
// samples are rejected and said so, and the floors are found from the rest.
TEST(BaroFaults, AStuckBarometerIsRejectedAndReported) {
  const sim::MotionSegment& s = tour().change("stairs");
  const double t0 = s.t_start - 5;
  const BaroOutcome o =
      run_baro(tour(), {"baro-stuck:" + std::to_string(t0) + ":" + std::to_string(t0 + 30)});
  ASSERT_TRUE(o.error.empty()) << o.error;
  EXPECT_GT(o.result.samples.stuck, 1000u) << describe(o);  // 30 s at 50 Hz
  EXPECT_NE(o.result.samples.summary().find("stuck"), std::string::npos);
  EXPECT_EQ(o.found, o.truth) << describe(o);
  EXPECT_LT(o.max_floor_error_m, 0.3) << describe(o);
}

TEST(BaroFaults, ANoisyBarometerIsNeverTakenForAStuckOne) {
  // Every run of the clean tour on three buildings: no sample is called stuck.
  for (const char* b : {"building1", "tower5", "campus"}) {
    const BaroOutcome o = run_baro(tour(b, 2), {});
    ASSERT_TRUE(o.error.empty()) << b << ": " << o.error;
    EXPECT_EQ(o.result.samples.stuck, 0u) << b;
    EXPECT_TRUE(o.floors_right) << b << ": " << describe(o);
  }
}

// Largest shift of a transition's middle against the clean run's [s].
double shift_from_clean(const BaroOutcome& o) {
  static const BaroOutcome clean = run_baro(tour(), {});
  double worst = 0;
  const auto& a = o.result.track.transitions;
  const auto& b = clean.result.track.transitions;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    worst = std::max(worst, std::abs(a[i].t_start + a[i].t_end - b[i].t_start - b[i].t_end) / 2);
  return worst;
}

// The barometer's clock steps back 5 s before the stairs: the step is found,
// reported and undone, so the floor changes keep their times.
TEST(BaroFaults, AClockStepBackInThePressureStreamIsUndone) {
  const double at = tour().change("stairs").t_start - 20;
  const BaroOutcome o = run_baro(tour(), {"baro-clock-jump:" + std::to_string(at) + ":-5"});
  ASSERT_TRUE(o.error.empty()) << o.error;
  EXPECT_TRUE(o.floors_right) << describe(o);
  EXPECT_EQ(o.result.samples.clock_jumps, 1u) << describe(o);
  EXPECT_EQ(o.result.samples.rejected(), 0u) << describe(o);
  ASSERT_EQ(o.result.samples.events.size(), 1u);
  EXPECT_NE(o.result.samples.events[0].find("the barometer's clock stepped back 5.00 s"),
            std::string::npos)
      << o.result.samples.events[0];
  EXPECT_LT(shift_from_clean(o), 0.1) << describe(o);
  EXPECT_LT(o.max_floor_error_m, 0.3) << describe(o);
}

// Forward, the pressure stream alone shows a 5 s gap, which it cannot tell
// from a dropout: the floors are right, their times 5 s late. (With the
// scans beside it, the mapper undoes it: LidarFaults below.)
TEST(BaroFaults, AClockStepForwardInThePressureStreamAloneIsAGap) {
  const double at = tour().change("stairs").t_start - 20;
  const BaroOutcome o = run_baro(tour(), {"baro-clock-jump:" + std::to_string(at) + ":5"});
  ASSERT_TRUE(o.error.empty()) << o.error;
  EXPECT_TRUE(o.floors_right) << describe(o);
  EXPECT_EQ(o.result.samples.clock_jumps, 0u);
  EXPECT_NEAR(shift_from_clean(o), 5.0, 0.1) << describe(o);
  EXPECT_LT(o.max_floor_error_m, 0.3) << describe(o);
}

// ---------------------------------------------------------------------------
// The LiDAR's faults (and clocks), mapped: the simulator's stream in the order
// a recorder gets it, fed to the mapper.

struct MapOutcome {
  sim::SimulationResult run;
  mapping::MapResult result;
  eval::MapMetrics metrics;
  std::vector<std::string> warnings;
  std::string text() const {
    return "floors " + std::to_string(metrics.floors) + (metrics.floors_match ? "" : " (wrong)") +
           ", transitions " + std::to_string(metrics.transitions) + ", floor error " +
           std::to_string(metrics.floor_altitude_error_m) + " m, elevation error " +
           std::to_string(metrics.elevation_error_m) + " m, ATE " + std::to_string(metrics.ate_m) +
           " m\n" + joined(warnings);
  }
};

// building1's stairs climb (seed 1), 1.6 deg azimuth steps (fast).
sim::SimulationConfig stairs_run(const std::vector<std::string>& faults) {
  sim::SimulationConfig c;
  c.scenario = "stairs";
  c.seed = 1;
  c.lidar.azimuth_step_deg = 1.6;
  c.faults = sim::parse_faults(faults);
  return c;
}

MapOutcome map_run(const sim::BuildingSpec& spec, const sim::SimulationConfig& c,
                   const std::string& scenario) {
  MapOutcome out;
  mapping::MappingConfig config;
  config.baro.start_floor = c.route ? c.route->start_floor
                                    : sim::plan_scenario(spec, sim::build_geometry(spec),
                                                         c.scenario, c.seed, c.duration, c.motion)
                                          .segments.front()
                                          .floor;
  std::vector<std::string> odometry_warnings;
  mapping::Mapper mapper(config, [&](const std::string& w) { odometry_warnings.push_back(w); });
  sim::SimulationSink sink;
  sink.on_scan_received = [&](const Scan& s, double) { mapper.add_scan(s); };
  sink.on_pressure = [&](const PressureSample& p) { mapper.add_pressure(p); };
  out.run = sim::simulate(spec, c, sink);
  out.result = mapper.finish();
  out.metrics = eval::map_metrics(out.result, spec, out.run, scenario);
  out.warnings = odometry_warnings;
  out.warnings.insert(out.warnings.end(), out.result.summary.warnings.begin(),
                      out.result.summary.warnings.end());
  return out;
}

const sim::BuildingSpec& building1() {
  static const sim::BuildingSpec spec = sim::building_preset("building1");
  return spec;
}

// When the stairs start on building1's stairs climb (seed 1).
double stairs_start() {
  static const double t = [] {
    const sim::BuildingGeometry geo = sim::build_geometry(building1());
    for (const auto& s : sim::plan_scenario(building1(), geo, "stairs", 1).segments)
      if (s.kind == "stairs") return s.t_start;
    return -1.0;
  }();
  return t;
}

bool warned(const MapOutcome& o, const std::string& what) {
  for (const std::string& w : o.warnings)
    if (w.find(what) != std::string::npos) return true;
  return false;
}

TEST(LidarFaults, TheCleanStairsClimbIsMappedRight) {
  const MapOutcome o = map_run(building1(), stairs_run({}), "stairs");
  EXPECT_TRUE(o.metrics.floors_match) << o.text();
  EXPECT_LT(o.metrics.elevation_error_m, 0.15) << o.text();
  EXPECT_LT(o.metrics.ate_m, 0.1) << o.text();
  EXPECT_TRUE(o.warnings.empty()) << o.text();
}

TEST(LidarFaults, TwoSecondsWithoutScansOnTheWayToTheStairs) {
  const double t = stairs_start() - 6;
  ASSERT_GT(t, 3);
  const MapOutcome o = map_run(
      building1(), stairs_run({"scan-gap:" + std::to_string(t) + ":" + std::to_string(t + 2)}),
      "stairs");
  // The recording lost 20 scans.
  EXPECT_EQ(o.run.scans, static_cast<std::size_t>(std::floor(o.run.motion.duration / 0.1)) - 20);
  EXPECT_TRUE(o.metrics.floors_match) << o.text();
  EXPECT_LT(o.metrics.elevation_error_m, 0.15) << o.text();
  EXPECT_LT(o.metrics.ate_m, 0.2) << o.text();
}

// 90 degrees ahead: the barometer still gives the floors and their heights,
// the odometry loses its way (metres of ATE), and the run says why.
TEST(LidarFaults, ALidarBlockedToNinetyDegreesAheadIsReported) {
  const MapOutcome o = map_run(building1(), stairs_run({"lidar-fov:90"}), "stairs");
  EXPECT_TRUE(o.metrics.floors_match) << o.text();
  EXPECT_LT(o.metrics.elevation_error_m, 0.2) << o.text();
  EXPECT_TRUE(warned(o, "the LiDAR is blocked to a sector")) << o.text();
}

// The LiDAR's clock steps 5 s either way before the stairs: the barometer's
// stamps, arriving with the scans, show that no time passed.
TEST(LidarFaults, AClockJumpInTheScanStreamIsFoundAndUndone) {
  const double at = stairs_start() - 10;
  for (const char* step : {"5", "-5"}) {
    const MapOutcome o = map_run(
        building1(), stairs_run({"scan-clock-jump:" + std::to_string(at) + ":" + step}), "stairs");
    EXPECT_TRUE(warned(o, "the LiDAR's clock stepped")) << step << ": " << o.text();
    EXPECT_TRUE(o.metrics.floors_match) << step << ": " << o.text();
    EXPECT_LT(o.metrics.elevation_error_m, 0.15) << step << ": " << o.text();
    EXPECT_LT(o.metrics.ate_m, 0.2) << step << ": " << o.text();
  }
}

TEST(LidarFaults, AClockJumpInThePressureStreamIsFoundAndUndoneWhenMapping) {
  const double at = stairs_start() - 10;
  for (const char* step : {"5"}) {  // back: sample_validation alone (BaroFaults above)
    const MapOutcome o = map_run(
        building1(), stairs_run({"baro-clock-jump:" + std::to_string(at) + ":" + step}), "stairs");
    EXPECT_TRUE(warned(o, "the barometer's clock stepped")) << step << ": " << o.text();
    EXPECT_TRUE(o.metrics.floors_match) << step << ": " << o.text();
    EXPECT_LT(o.metrics.elevation_error_m, 0.15) << step << ": " << o.text();
  }
}

// The robot stands still in a moving car on every ride: the LiDAR sees a
// still scene (the car's walls move with it), the barometer alone says how far
// it went. tower5: four storeys in one ride.
TEST(LidarFaults, StandingStillInACarRidingFourStoreys) {
  const sim::BuildingSpec spec = sim::building_preset("tower5");
  sim::SimulationConfig c;
  c.lidar.azimuth_step_deg = 1.6;
  c.seed = 4;
  c.route = sim::parse_route_yaml(
      "start: {floor: 1, x: 8.0, y: 8.0, yaw_deg: 180}\n"
      "steps:\n"
      "  - pause: 3\n"
      "  - elevator: {to: 5, via: E0}\n"
      "  - pause: 5\n");
  const MapOutcome o = map_run(spec, c, "elevator");
  ASSERT_EQ(o.result.folder.transitions.size(), 1u) << o.text();
  const auto& t = o.result.folder.transitions[0];
  EXPECT_EQ(t.kind, "elevator");
  EXPECT_EQ(t.from_floor, 1);
  EXPECT_EQ(t.to_floor, 5);
  EXPECT_TRUE(o.metrics.floors_match) << o.text();
  EXPECT_LT(o.metrics.elevation_error_m, 0.15) << o.text();  // of 14.56 m
}

// ---------------------------------------------------------------------------
// `munes simulate --fault` and what the commands say.

TEST(FaultCli, ABadFaultGetsOneLineNamingIt) {
  for (const char* bad : {"baro-dropout:100", "baro-stuck:30:10", "lidar-fov:0", "lidar-fov:x",
                          "scan-clock-jump:10:0", "baro-front:50", "sun-flare"}) {
    const auto r = test::run_cli("simulate --out " + (work_dir() / "bad").string() +
                                 " --duration 5 --fault " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find(std::string("--fault '") + bad + "'"), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
}

TEST(FaultCli, TheRecordingCarriesTheFaultsAndTheCommandsSayWhy) {
  const fs::path out = work_dir() / "faulty";
  const auto r = test::run_cli(
      "simulate -q --scenario same-floor --building building1 --seed 2 --duration 20 "
      "--azimuth-step 4 --fault baro-none --fault scan-gap:5:7 --fault scan-clock-jump:12:-3 "
      "--out " +
      out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const io::BagInfo info = io::read_bag_info((out / "run.bag").string());
  ASSERT_EQ(info.topics.size(), 1u);  // no /pressure at all
  EXPECT_EQ(info.topics[0].topic, "/velodyne_points");
  EXPECT_EQ(info.topics[0].count, 180u);  // 200 less the 2 s gap
  // Recorded when they arrived: the bag's times go on through the clock's step.
  EXPECT_NEAR(info.topics[0].last_stamp - info.topics[0].first_stamp, 19.9, 1e-6);
  std::ifstream js(out / "segments.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["faults"],
            nlohmann::json::array({"baro-none", "scan-gap:5:7", "scan-clock-jump:12:-3"}));

  const auto baro = test::run_cli("baro --bag " + (out / "run.bag").string());
  EXPECT_EQ(baro.code, 2) << baro.out;
  EXPECT_NE(baro.out.find("has no messages on /pressure"), std::string::npos) << baro.out;
  const auto map = test::run_cli("map -q --bag " + (out / "run.bag").string() + " --out " +
                                 (out / "map").string());
  EXPECT_EQ(map.code, 0) << map.out;
  EXPECT_NE(map.out.find("no messages on /pressure"), std::string::npos) << map.out;
  EXPECT_NE(map.out.find("the LiDAR's clock stepped back 3.00 s"), std::string::npos) << map.out;
}

}  // namespace
