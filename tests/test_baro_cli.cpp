// `munes baro --csv ...` end to end, and the CSV reader under it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "baro_synthetic.hpp"
#include "munes/baro/pressure_altitude.hpp"
#include "munes/core/error.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/pressure_csv.hpp"

namespace fs = std::filesystem;
using munes::InputError;

namespace {

class BaroCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("munes_baro_cli_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // Runs munes with `args`; returns the exit code, fills out/err.
  int munes(const std::string& args) {
    const std::string cmd = std::string(MUNES_CLI) + " " + args + " >" + (dir_ / "out").string() +
                            " 2>" + (dir_ / "err").string();
    const int status = std::system(cmd.c_str());
    out_ = slurp(dir_ / "out");
    err_ = slurp(dir_ / "err");
    return WEXITSTATUS(status);
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  // A 1 Hz phone-like log in kPa: 30 s on the start floor, a lift up two 3.5 m
  // storeys at 1 m/s, 30 s on top; missing samples (-1) and empty fields inside.
  std::string lift_log(bool iso_time) {
    std::string csv = "t,baro_pressure,other\n";
    for (int i = 0; i < 70; ++i) {
      const double z = std::clamp(i - 30.0, 0.0, 7.0);
      const double kpa = munes::baro::pressure_from_altitude(z, 101000.0) / 1000.0;
      std::string p = std::to_string(kpa);
      if (i == 12) p = "-1";
      if (i == 50) p = "";
      char stamp[64];
      if (iso_time)
        std::snprintf(stamp, sizeof stamp, "2017-02-04T16:%02d:%02d.500Z", 43 + i / 60, i % 60);
      else
        std::snprintf(stamp, sizeof stamp, "%d", 1000 + i);
      csv += std::string(stamp) + "," + p + ",x\n";
    }
    return csv;
  }

  fs::path dir_;
  std::string out_, err_;
};

}  // namespace

TEST_F(BaroCli, LiftLogInKpaGivesOneElevatorTransitionInJson) {
  for (bool iso : {false, true}) {
    const std::string csv = write("lift.csv", lift_log(iso));
    ASSERT_EQ(munes("baro --csv " + csv +
                    " --time-column t --pressure-column baro_pressure --pressure-unit kPa --json"),
              0)
        << err_;
    const auto j = nlohmann::json::parse(out_);
    ASSERT_EQ(j["transitions"].size(), 1u) << out_;
    EXPECT_EQ(j["transitions"][0]["from_floor"], 0);
    EXPECT_EQ(j["transitions"][0]["to_floor"], 2);
    EXPECT_EQ(j["transitions"][0]["kind"], "elevator");
    EXPECT_NEAR(j["transitions"][0]["dz_m"].get<double>(), 7.0, 0.15);
    EXPECT_EQ(j["final_floor"], 2);
    EXPECT_EQ(j["samples"]["missing"], 2);
    EXPECT_EQ(j["samples"]["read"], 70);
    ASSERT_TRUE(j["floors"].is_array());
    EXPECT_TRUE(j["floors"][0].contains("index") && j["floors"][0].contains("altitude_m"));
  }
}

TEST_F(BaroCli, FloorTableAndStartFloorAndAtomicOut) {
  const std::string csv = write("lift.csv", lift_log(false));
  // Tall storeys: 7 m is one storey up from floor 3 here, not two.
  const std::string floors = write("floors.json",
                                   R"([{"index": 3, "altitude_m": 0.0},
                                       {"index": 4, "altitude_m": 7.2},
                                       {"index": 5, "altitude_m": 13.0}])");
  const std::string out = (dir_ / "result.json").string();
  ASSERT_EQ(munes("baro --csv " + csv +
                  " --time-column t --pressure-column baro_pressure --pressure-unit kPa"
                  " --floors " +
                  floors + " --start-floor 3 --out " + out),
            0)
      << err_;
  EXPECT_NE(out_.find("final floor: 4"), std::string::npos) << out_;
  EXPECT_FALSE(fs::exists(out + ".part"));
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["final_floor"], 4);
  EXPECT_EQ(j["floors"].size(), 3u);
}

TEST_F(BaroCli, BadInputsAreOneLineErrorsWithExitCode2) {
  const std::string csv = write("lift.csv", lift_log(false));
  const std::string base = "baro --csv " + csv + " --time-column t --pressure-unit kPa";
  auto one_line_error = [&](const std::string& args, const std::string& needle) {
    EXPECT_EQ(munes(args), 2) << args;
    EXPECT_EQ(err_.rfind("munes: error: ", 0), 0u) << err_;
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
    EXPECT_NE(err_.find(needle), std::string::npos) << err_;
  };
  one_line_error(base + " --pressure-column nope", "no column 'nope'");
  one_line_error(base + " --pressure-column baro_pressure --method magic", "magic");
  one_line_error("baro --csv " + csv +
                     " --time-column t --pressure-column baro_pressure"
                     " --pressure-unit psi",
                 "psi");
  one_line_error("baro --csv " + write("empty.csv", "") + " --time-column t", "empty");
  one_line_error("baro --csv " + (dir_ / "absent.csv").string(), "does not exist");
  one_line_error(
      base + " --pressure-column baro_pressure --floors " + write("bad.json", "[{\"index\": 1}]"),
      "altitude_m");
  one_line_error(base + " --pressure-column other", "usable");  // all text: no samples
}

// A corrupt stamp costs its sample alone, and stderr says so as munes map
// does (it was counted in the JSON only).
TEST_F(BaroCli, ACorruptStampIsDroppedWithAWarning) {
  std::string log = lift_log(false);
  const std::size_t at = log.find("\n1020,");
  ASSERT_NE(at, std::string::npos);
  log.replace(at, 6, "\n9020,");  // 8000 s ahead of the samples after it
  const std::string csv = write("stamp.csv", log);
  ASSERT_EQ(munes("baro --csv " + csv +
                  " --time-column t --pressure-column baro_pressure --pressure-unit kPa --json"),
            0)
      << err_;
  const auto j = nlohmann::json::parse(out_);
  EXPECT_EQ(j["samples"]["time_outliers"], 1);
  ASSERT_EQ(j["transitions"].size(), 1u) << out_;  // the lift is still found
  EXPECT_EQ(err_,
            "munes: warning: pressure samples: 70 read, 67 accepted, 2 missing, 1 with a stamp "
            "ahead of the samples after it\n");
}

TEST_F(BaroCli, BagInputGivesTheSameLift) {
  const std::string bag = (dir_ / "lift.bag").string();
  {
    munes::io::BagWriter writer(bag);
    for (int i = 0; i < 700; ++i) {  // 10 Hz: 30 s still, a 7 m ride at 1 m/s, 33 s still
      const double t = 100.0 + i * 0.1;
      const double z = std::clamp(t - 130.0, 0.0, 7.0);
      writer.write_pressure("/pressure", {t, munes::baro::pressure_from_altitude(z, 101000.0), 0});
    }
    writer.close();
  }
  ASSERT_EQ(munes("baro --bag " + bag + " --json"), 0) << err_;
  const auto j = nlohmann::json::parse(out_);
  ASSERT_EQ(j["transitions"].size(), 1u) << out_;
  EXPECT_EQ(j["transitions"][0]["kind"], "elevator");
  EXPECT_EQ(j["final_floor"], 2);
  EXPECT_EQ(munes("baro --bag " + bag + " --pressure-topic /nothing"), 2);
}

TEST(PressureCsv, TimeAsSecondsOrIso8601) {
  EXPECT_DOUBLE_EQ(munes::io::parse_time_seconds("12.5"), 12.5);
  EXPECT_NEAR(munes::io::parse_time_seconds("2017-02-04T16:43:23.463Z"), 1486226603.463, 1e-6);
  EXPECT_NEAR(munes::io::parse_time_seconds("2017-02-04T17:43:23.463+01:00"), 1486226603.463, 1e-6);
  EXPECT_NEAR(munes::io::parse_time_seconds("2017-02-04 16:43:23"), 1486226603.0, 1e-6);
  EXPECT_TRUE(std::isnan(munes::io::parse_time_seconds("yesterday")));
  EXPECT_TRUE(std::isnan(munes::io::parse_time_seconds("")));
}

// Issue 21, case 2, as a user gives it: a 100 Hz phone log in hPa, standing
// still, stairs up 5 m, 50 s on that floor, a fast lift up 13 m, walking on.
// The default method must find both changes, as the paper's rule does.
TEST_F(BaroCli, PhoneLogInHpaGivesStairsThenElevatorWithBothMethods) {
  munes::test::SyntheticEffects fx;
  fx.noise_pa = 0.0;
  fx.wander_pa = 2.0;
  fx.stairwell_offset_pa = 0.0;
  fx.door_transient_pa = 0.0;
  munes::test::SyntheticRecording rec(fx);
  rec.hold(25).stairs(5.0, 16).hold(50).elevator(13.0, 1.5, 1.0).hold(40);
  std::string csv = "time,pressure\n";
  for (const munes::PressureSample& s : rec.pressure()) {
    char line[64];
    std::snprintf(line, sizeof line, "%.2f,%.4f\n", 1500000000.0 + s.stamp, s.pressure_pa / 100.0);
    csv += line;
  }
  const std::string path = write("phone.csv", csv);
  for (const std::string method : {"plateau", "threshold"}) {
    SCOPED_TRACE(method);
    ASSERT_EQ(munes("baro --csv " + path + " --pressure-unit hPa --json --method " + method), 0)
        << err_;
    const auto t = nlohmann::json::parse(out_)["transitions"];
    ASSERT_EQ(t.size(), 2u) << out_;
    EXPECT_EQ(t[0]["kind"], "stairs");
    EXPECT_EQ(t[1]["kind"], "elevator");
    EXPECT_EQ(t[0]["to_floor"], t[1]["from_floor"]);
    // Each change has its own span, and the floor between them lasts tens of seconds.
    EXPECT_GT(t[0]["t_start_s"].get<double>(), 1500000000.0 + 20.0);
    EXPECT_GT(t[1]["t_start_s"].get<double>() - t[0]["t_end_s"].get<double>(), 30.0);
    EXPECT_NEAR(t[0]["dz_m"].get<double>() + t[1]["dz_m"].get<double>(), 18.0, 0.8);
  }
}
