#pragma once
// `munes report`: one self-contained HTML page of a map folder, its planned
// routes and (with a truth folder) its evaluation. three.js is inlined from
// Debian's libjs-three when the page is written, so the page needs no network.
#include <string>
#include <vector>

namespace munes::cli {

struct ReportOptions {
  std::string map_dir;
  std::vector<std::string> plans;  ///< itinerary JSON files (`munes plan --json`, demo)
  std::string truth_dir;           ///< a `munes simulate` folder; empty: no evaluation
  std::string out;
  /// Where three.min.js and examples/js/controls/OrbitControls.js are;
  /// empty: $MUNES_THREE_DIR, else Debian's /usr/share/javascript/three.
  std::string three_dir;
  std::size_t max_points = 300000;  ///< the 3D view's cloud is thinned to at most this many
  bool force = false;
  bool quiet = false;
};

/// Writes o.out atomically; InputError names what is missing or malformed.
void write_report(const ReportOptions& o);
int run_report(const ReportOptions& o);

}  // namespace munes::cli
