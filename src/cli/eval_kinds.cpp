#include <iostream>

#include "commands.hpp"
#include "mount.hpp"
#include "munes/core/error.hpp"
#include "munes/eval/transition_kinds.hpp"

namespace munes::cli {

int run_eval_kinds(const EvalKindsOptions& o) {
  if (o.seeds < 1 || o.seeds > 1000) throw InputError("--seeds must be between 1 and 1000");
  if (!(o.azimuth_step_deg >= 0.1 && o.azimuth_step_deg <= 10))
    throw InputError("--azimuth-step must be between 0.1 and 10 deg");
  for (const std::string& s : o.scenarios)
    if (s != "stairs" && s != "elevator" && s != "tour")
      throw InputError("--scenarios takes stairs, elevator or tour, not '" + s + "'");
  eval::TransitionKindsOptions opt;
  if (!o.buildings.empty()) opt.buildings = o.buildings;
  opt.scenarios = o.scenarios;
  opt.seeds = o.seeds;
  opt.first_seed = o.first_seed;
  opt.azimuth_step_deg = o.azimuth_step_deg;
  opt.mount = mount_from_option(o.mount);
  const eval::TransitionKindsResult r = eval::evaluate_transition_kinds(opt);
  std::cout << (o.json ? eval::transition_kinds_json(r) : eval::transition_kinds_text(r));
  return kOk;
}

}  // namespace munes::cli
