// SIGINT or SIGTERM during `simulate` or `odometry`: exit 130 and complete
// outputs of what was done (odometry) or none (simulate), never a partial
// file that looks whole.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>
#include <vector>

#include "munes/io/tum.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"

namespace fs = std::filesystem;
using namespace munes;

namespace {

// Runs the CLI with `args`, sends `sig` after `after_ms`, returns the exit
// code (-1 when it did not exit normally).
int interrupted_run(const std::vector<std::string>& args, int sig, int after_ms) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    std::vector<char*> argv{const_cast<char*>(MUNES_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(MUNES_CLI, argv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(after_ms));
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool any_part_file(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".part") return true;
  return false;
}

}  // namespace

TEST(Interrupt, ASimulationInterruptedLeavesNothing) {
  const fs::path parent = test::scratch_dir("interrupt") / "sims", out = parent / "sim";
  for (int sig : {SIGINT, SIGTERM}) {
    fs::remove_all(parent);
    fs::create_directories(parent);
    // The whole tour takes tens of seconds; 1.5 s is inside its scans.
    const int code =
        interrupted_run({"simulate", "-q", "--scenario", "tour", "--out", out}, sig, 1500);
    ASSERT_EQ(code, 130) << "signal " << sig;
    EXPECT_TRUE(fs::is_empty(parent)) << "no folder, no staging folder";
  }
}

TEST(Interrupt, OdometryInterruptedWritesThePosesOfTheScansRead) {
  const fs::path dir = test::scratch_dir("interrupt");
  const auto sim =
      test::run_cli("simulate -q --scenario stairs --duration 40 --out " + (dir / "run").string());
  ASSERT_EQ(sim.code, 0) << sim.out;
  const fs::path tum = dir / "odometry.tum";
  const int code = interrupted_run(
      {"odometry", "-q", "--bag", dir / "run" / "run.bag", "--out", tum}, SIGINT, 2500);
  if (code == 0) GTEST_SKIP() << "the run finished before the signal";
  ASSERT_EQ(code, 130);
  ASSERT_TRUE(fs::exists(tum));
  const auto poses = io::read_tum(tum.string()).poses();
  EXPECT_GT(poses.size(), 0u);
  EXPECT_LT(poses.size(), 400u);  // 40 s at 10 Hz
  for (std::size_t i = 1; i < poses.size(); ++i) EXPECT_GT(poses[i].stamp, poses[i - 1].stamp);
  EXPECT_FALSE(any_part_file(dir));
}
