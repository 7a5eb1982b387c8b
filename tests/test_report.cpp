// `munes report` as a user opens it: a mapped simulated run, a route planned
// on it and the run's ground truth make one HTML page that headless Chromium
// draws offline with no script error, every canvas drawn; bad input gets one
// clear line and leaves nothing behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "munes/io/tum.hpp"
#include "support/chromium.hpp"
#include "support/png.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"
#include "support/tour_run.hpp"

namespace {

namespace fs = std::filesystem;
using munes::test::run_cli;

const fs::path& work_dir() { return munes::test::scratch_dir("test_report"); }

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// building1's tour (stairs up, elevator down) mapped with the barometer
// (support/tour_run.hpp), a route planned on the map from the start to the
// highest floor, and the report of all three.
struct Run {
  fs::path recording, map, plan, report;
};

const Run& run() {
  static const Run r = [] {
    const munes::test::TourRun& tour = munes::test::tour_run();
    Run out;
    out.recording = tour.recording();
    out.map = tour.map();
    out.plan = work_dir() / "plan.json";
    out.report = work_dir() / "report.html";
    // The floor the run starts on, and the middle of its longest stay on the
    // highest floor (away from the stairs' ends), from the simulator's segments.
    const nlohmann::json segments =
        nlohmann::json::parse(read_file(out.recording / "segments.json"));
    const int first = segments["segments"].front()["floor"].get<int>();
    int last = first;
    double t_top = 0, longest = -1;
    for (const auto& seg : segments["segments"]) {
      if (!seg.contains("floor")) continue;
      const int floor = seg["floor"].get<int>();
      const double t0 = seg["t_start_s"].get<double>(), t1 = seg["t_end_s"].get<double>();
      if (floor > last || (floor == last && t1 - t0 > longest)) {
        last = floor;
        longest = t1 - t0;
        t_top = (t0 + t1) / 2;
      }
    }
    // From where the run started to where it was mapped at that time.
    const auto poses = munes::io::read_tum((out.map / "trajectory.tum").string()).poses();
    const auto top =
        std::min_element(poses.begin(), poses.end(), [&](const auto& a, const auto& b) {
          return std::abs(a.stamp - t_top) < std::abs(b.stamp - t_top);
        });
    auto at = [](int floor, const munes::StampedPose& p) {
      return std::to_string(floor) + ":" + std::to_string(p.position.x()) + "," +
             std::to_string(p.position.y());
    };
    auto plan = munes::test::run_shell(std::string(MUNES_CLI) + " plan --json --map " +
                                       out.map.string() + " --from " + at(first, poses.front()) +
                                       " --to " + at(last, *top) + " > " + out.plan.string());
    EXPECT_EQ(plan.code, 0) << plan.out;
    auto report = run_cli("report -q --map " + out.map.string() + " --plan " + out.plan.string() +
                          " --truth " + out.recording.string() + " --out " + out.report.string());
    EXPECT_EQ(report.code, 0) << report.out;
    return out;
  }();
  return r;
}

nlohmann::json self_test(const fs::path& page) {
  const fs::path log = work_dir() / "chromium.log";
  const auto dom = munes::test::chromium_dump_dom(page.string(), "#selftest", log.string());
  EXPECT_EQ(dom.code, 0) << dom.out.substr(0, 500);
  std::istringstream lines(read_file(log));
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(line.find("CONSOLE"), std::string::npos) << "the page logged: " << line;
  const std::string key = "data-selftest=\"";
  const std::size_t at = dom.out.find(key);
  if (at == std::string::npos) {
    ADD_FAILURE() << "the page did not finish its self-test";
    return {};
  }
  std::string text =
      dom.out.substr(at + key.size(), dom.out.find('"', at + key.size()) - at - key.size());
  for (std::size_t i; (i = text.find("&quot;")) != std::string::npos;) text.replace(i, 6, "\"");
  for (std::size_t i; (i = text.find("&amp;")) != std::string::npos;) text.replace(i, 5, "&");
  return nlohmann::json::parse(text);
}

TEST(Report, EveryCanvasDrawsWithNoScriptError) {
  const nlohmann::json t = self_test(run().report);
  ASSERT_TRUE(t.is_object());
  EXPECT_TRUE(t["webgl"].get<bool>());
  EXPECT_TRUE(t["errors"].empty()) << t["errors"].dump();
  std::set<std::string> ids;
  for (const auto& c : t["canvases"]) {
    ids.insert(c["id"].get<std::string>());
    EXPECT_GT(c["colours"].get<int>(), 2) << c["id"] << " is blank";
  }
  for (const char* id :
       {"view3d-canvas", "plot-pressure", "plot-altitude", "topview-1", "topview-2", "timeline-0"})
    EXPECT_TRUE(ids.count(id)) << id << " missing";
}

TEST(Report, AScreenshotIsNotBlank) {
  const fs::path png = work_dir() / "report.png";
  const auto shot =
      munes::test::chromium_screenshot(run().report.string(), png.string(), 1200, 1400);
  ASSERT_EQ(shot.code, 0) << shot.out.substr(0, 500);
  const munes::test::Image img = munes::test::read_png(png.string());
  ASSERT_GT(img.width, 0) << "not a PNG";
  std::set<std::uint32_t> colours;
  std::size_t dark = 0;  // the 3D view's background and its points
  for (const auto& p : img.rgb) {
    colours.insert((p[0] << 16) | (p[1] << 8) | p[2]);
    if (p[0] < 60 && p[1] < 60 && p[2] < 60) ++dark;
  }
  EXPECT_GT(colours.size(), 200u);
  EXPECT_GT(static_cast<double>(dark) / img.rgb.size(), 0.1) << "the 3D view did not show";
}

TEST(Report, IsOneFileThatNeedsNoNetwork) {
  const std::string page = read_file(run().report);
  EXPECT_LT(page.size(), 20u << 20);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_NE(page.find("OrbitControls"), std::string::npos);  // three.js inlined
  EXPECT_NE(page.find("munes.report-data/1"), std::string::npos);
}

TEST(Report, BadInputGetsOneLineAndLeavesNoFile) {
  const fs::path out = work_dir() / "bad.html";
  auto r = run_cli("report --map " + (work_dir() / "nope").string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));

  r = run_cli("report --map " + run().map.string() + " --plan " +
              (run().map / "floors.json").string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("munes.itinerary/1"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));

  r = run_cli("report --map " + run().map.string() + " --three-dir " + work_dir().string() +
              " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("libjs-three"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));

  const std::string before = read_file(run().report);
  r = run_cli("report --map " + run().map.string() + " --out " + run().report.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--force"), std::string::npos) << r.out;
  EXPECT_TRUE(read_file(run().report) == before) << "the existing report was changed";
  for (const auto& e : fs::directory_iterator(work_dir()))
    EXPECT_NE(e.path().extension(), ".part") << e.path();
}

}  // namespace
