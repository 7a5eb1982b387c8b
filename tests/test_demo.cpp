// `munes demo` as a newcomer runs it (what `make demo` runs): the whole
// system on building1's simulated tour, every output left behind, and the
// paper's example choosing the elevator with the car at hand and the stairs
// with the car upstairs, on the mapped navigation map.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& work_dir() { return munes::test::scratch_dir("test_demo"); }

TEST(Demo, RunsTheWholeSystemAndLeavesEveryOutput) {
  // The folder of an earlier demo cut short: its outputs are replaced.
  const fs::path out = work_dir() / "demo";
  fs::create_directories(out / "recording");
  std::ofstream(out / "demo.json") << R"({"format": "munes.demo/1", "status": "running"})";
  std::ofstream(out / "recording" / "run.bag") << "a bag cut short";
  // stdout alone: the progress lines go to stderr and must not mix in.
  const auto r = munes::test::run_shell(std::string(MUNES_CLI) + " demo --out " + out.string() +
                                        " 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("scans:"), std::string::npos) << "progress on stdout";
  for (const char* line : {"floor 1 -> 2: stairs", "floor 2 -> 1: elevator", "report: "})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;

  for (const char* f :
       {"recording/run.bag", "recording/groundtruth.tum", "map/map.pcd", "map/trajectory.tum",
        "map/altitude.csv", "result.bag", "report.html", "plans/tour.json", "demo.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "demo.json");
  const nlohmann::json demo = nlohmann::json::parse(in);
  EXPECT_EQ(demo["format"], "munes.demo/1");
  EXPECT_EQ(demo["status"], "done");
  ASSERT_EQ(demo["routes"].size(), 3u);
  EXPECT_TRUE(demo["routes"][0]["rides"].get<bool>()) << "the car at hand: ride";
  EXPECT_FALSE(demo["routes"][1]["rides"].get<bool>()) << "the car upstairs: stairs";
  EXPECT_LT(demo["ate_m"].get<double>(), 0.1);
  EXPECT_LT(demo["floor_altitude_error_m"].get<double>(), 0.1);
  for (const auto& route : demo["routes"]) {
    std::ifstream plan(out / route["file"].get<std::string>());
    EXPECT_EQ(nlohmann::json::parse(plan)["format"], "munes.itinerary/1");
  }

  EXPECT_GT(fs::file_size(out / "recording" / "run.bag"), 1000000u) << "the old bag was kept";
}

TEST(Demo, RefusesAFolderThatIsNotAnEarlierDemos) {
  const fs::path out = work_dir() / "someone-elses";
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "keep me\n";
  const auto r = munes::test::run_cli("demo -q --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("not an earlier demo"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
}

}  // namespace
