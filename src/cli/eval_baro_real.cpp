#include <cstdlib>
#include <iostream>

#include "commands.hpp"
#include "munes/eval/baro_real.hpp"

namespace munes::cli {

int run_eval_baro_real(const EvalBaroRealOptions& o) {
  std::string dir = o.data;
  if (dir.empty()) {
    const char* env = std::getenv("MUNES_REAL_DATA_DIR");
    dir = std::string(env ? env : "../shared/data/real") + "/baro/nyc-floor-trials";
  }
  const eval::BaroRealReport report = eval::evaluate_baro_real(dir);
  std::cout << (o.json ? eval::baro_real_json(report) + "\n" : eval::baro_real_text(report));
  return kOk;
}

}  // namespace munes::cli
