#include "munes/baro/baro_json.hpp"

namespace munes::baro {

nlohmann::json floors_json(const std::vector<FloorEntry>& floors) {
  nlohmann::json j = nlohmann::json::array();
  for (const FloorEntry& f : floors)
    j.push_back({{"index", f.index}, {"altitude_m", f.altitude_m}});
  return j;
}

nlohmann::json transitions_json(const std::vector<Transition>& transitions) {
  nlohmann::json j = nlohmann::json::array();
  for (const Transition& t : transitions) {
    nlohmann::json cues = nlohmann::json::object();
    for (const transit::KindCue& c : t.kind_cues)
      cues[c.name] = {{"value", c.value}, {"vote", c.vote}, {"weight", c.weight}};
    j.push_back({{"t_start_s", t.t_start},
                 {"t_end_s", t.t_end},
                 {"t_motion_start_s", t.t_motion_start},
                 {"t_motion_end_s", t.t_motion_end},
                 {"from_floor", t.from_floor},
                 {"to_floor", t.to_floor},
                 {"dz_m", t.dz_m},
                 {"kind", to_string(t.kind)},
                 {"kind_confidence", t.kind_confidence},
                 {"kind_cues", cues},
                 {"kind_cues_against", t.kind_cues_against}});
  }
  return j;
}

nlohmann::json sample_report_json(const SampleReport& s) {
  return {{"read", s.read},
          {"accepted", s.accepted},
          {"missing", s.missing},
          {"not_finite", s.not_finite},
          {"non_positive", s.non_positive},
          {"out_of_range", s.out_of_range},
          {"spikes", s.spikes},
          {"time_not_increasing", s.time_not_increasing},
          {"time_outliers", s.time_outliers},
          {"stuck", s.stuck},
          {"clock_jumps", s.clock_jumps},
          {"events", s.events}};
}

nlohmann::json result_json(const BaroResult& r) {
  return {{"floors", floors_json(r.track.floors)},
          {"transitions", transitions_json(r.track.transitions)},
          {"final_floor", r.track.final_floor},
          {"samples", sample_report_json(r.samples)}};
}

}  // namespace munes::baro
