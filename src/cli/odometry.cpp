// `munes odometry --bag FILE --out traj.tum`: one TUM pose per scan, stamped
// with the scan's header stamp; warnings go to stderr once per kind.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "commands.hpp"
#include "interrupt.hpp"
#include "munes/core/error.hpp"
#include "munes/core/stamp_outliers.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/tum.hpp"
#include "munes/odometry/lidar_odometry.hpp"
#include "progress.hpp"

namespace munes::cli {

int run_odometry(const OdometryOptions& o) {
  if (!(o.keyframe_distance > 0)) throw InputError("--keyframe-distance must be positive");
  if (!(o.keyframe_angle_deg > 0)) throw InputError("--keyframe-angle must be positive");
  io::check_output_file(o.out, {o.bag}, "--out");
  const io::BagInfo info = io::read_bag_info(o.bag);
  std::uint64_t expected = 0;
  for (const io::BagTopicInfo& t : info.topics)
    if (t.topic == o.scan_topic) expected = t.count;
  if (expected == 0) throw InputError("bag '" + o.bag + "' has no messages on " + o.scan_topic);

  odometry::OdometryConfig config = o.params.mapping.odometry;
  config.keyframes.distance = o.keyframe_distance;
  config.keyframes.angle_deg = o.keyframe_angle_deg;
  config.keep_keyframes = false;
  odometry::LidarOdometry odom(config, [](const std::string& message) {
    std::fprintf(stderr, "munes: warning: %s\n", message.c_str());
  });
  Progress progress("odometry: scans", o.quiet);
  const auto start = std::chrono::steady_clock::now();
  io::BagReadOptions options;
  options.scan_topic = o.scan_topic;
  StampOutlierFilter<Scan> stamps;
  std::size_t read = 0;
  io::BagReadReport report;
  bool interrupted = false;
  {
    const InterruptScope signals;
    try {
      report = io::read_bag(
          o.bag, options,
          [&](const Scan& scan) {
            if (signals.requested()) throw Interrupted();
            if (auto released = stamps.push(scan)) odom.process(*released);
            progress.update(++read, expected);
          },
          nullptr);
    } catch (const Interrupted&) {
      interrupted = true;  // the poses of the scans read so far are written
    }
  }
  if (auto last = stamps.finish()) odom.process(*last);
  progress.finish();
  if (interrupted)
    std::fprintf(stderr, "munes: warning: interrupted: writing the poses of the %zu scans read\n",
                 read);
  for (const std::string& w : report.warnings)
    std::fprintf(stderr, "munes: warning: %s\n", w.c_str());
  if (stamps.dropped() > 0)
    std::fprintf(stderr, "munes: warning: %zu scans dropped: stamp ahead of the scans after it\n",
                 stamps.dropped());
  if (odom.trajectory().empty())
    throw InputError("no scan in '" + o.bag + "' could be used (all empty or invalid)");
  io::write_tum(o.out, odom.trajectory());

  const odometry::OdometrySummary& s = odom.summary();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet)
    std::printf(
        "odometry: %zu scans (%zu skipped), path %.2f m, %zu keyframes, %zu degenerate, "
        "%zu vertically unconstrained, %.2f ms a scan, %.1f s -> %s\n",
        s.accepted, s.skipped, s.path_length_m, s.keyframes, s.degenerate, s.vertical_degenerate,
        s.accepted ? s.total_ms / s.accepted : 0.0, seconds, o.out.c_str());
  return interrupted ? kInterrupted : kOk;
}

}  // namespace munes::cli
