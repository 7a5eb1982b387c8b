#pragma once
// JSON forms of the barometer results, shared by the CLI and the evaluations.
#include <nlohmann/json.hpp>
#include <vector>

#include "munes/baro/baro_pipeline.hpp"

namespace munes::baro {

/// [{"index", "altitude_m"}], the floors.json form.
nlohmann::json floors_json(const std::vector<FloorEntry>& floors);
/// [{"t_start", "t_end", "from_floor", "to_floor", "dz_m", "kind"}]
nlohmann::json transitions_json(const std::vector<Transition>& transitions);
nlohmann::json sample_report_json(const SampleReport& report);
/// {"floors", "transitions", "final_floor", "samples"}
nlohmann::json result_json(const BaroResult& result);

}  // namespace munes::baro
