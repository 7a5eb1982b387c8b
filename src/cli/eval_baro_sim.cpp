#include <iostream>

#include "commands.hpp"
#include "munes/core/error.hpp"
#include "munes/eval/baro_sim.hpp"

namespace munes::cli {

int run_eval_baro_sim(const EvalBaroSimOptions& o) {
  if (o.seeds < 1 || o.seeds > 1000) throw InputError("--seeds must be between 1 and 1000");
  eval::BaroSimOptions opt;
  opt.buildings = o.buildings;
  opt.scenarios = o.scenarios;
  opt.seeds = o.seeds;
  opt.clean = o.clean;
  const auto rows = eval::evaluate_baro_sim(opt);
  std::cout << (o.json ? eval::baro_sim_json(rows) : eval::baro_sim_text(rows));
  return kOk;
}

}  // namespace munes::cli
