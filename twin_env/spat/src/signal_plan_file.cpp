#include "vil/spat/signal_plan_file.hpp"

namespace vil::spat {

const PlannedIntersection* SignalPlan::find(const std::string& tls_id) const {
  for (const auto& x : intersections) {
    if (x.tls_id == tls_id) {
      return &x;
    }
  }
  return nullptr;
}

SignalPlan read_signal_plan(config::ConfigReader& reader) {
  SignalPlan plan;
  for (auto& i : reader.section_list("intersections")) {
    PlannedIntersection x;
    x.tls_id = i.text("tls");
    x.j2735_id = static_cast<std::uint16_t>(i.integer("j2735_id", 0, 65535));
    x.offset_s = i.number("offset_s", -86400.0, 86400.0);
    for (auto link : i.integer_list("through_links", 0, 255)) {  // against the light's links: check_signal_plan
      x.through_links.push_back(static_cast<int>(link));
    }
    for (auto& p : i.section_list("phases")) {
      x.phases.push_back({p.number("duration_s", 0.1, 3600.0), p.text("state")});
    }
    plan.intersections.push_back(std::move(x));
  }
  return plan;
}

core::Status check_signal_plan(const SignalPlan& plan) {
  if (plan.intersections.empty()) {
    return core::make_error("signal plan: no intersections");
  }
  for (const auto& x : plan.intersections) {
    const std::string where = "signal plan: intersection '" + x.tls_id + "': ";
    if (x.phases.empty()) {
      return core::make_error(where + "phases: empty");
    }
    for (std::size_t k = 0; k < x.phases.size(); ++k) {
      if (x.phases[k].state.size() != x.phases.front().state.size()) {
        return core::make_error(where + "phases[" + std::to_string(k) + "].state '" + x.phases[k].state + "' has " +
                                std::to_string(x.phases[k].state.size()) + " links, phases[0] has " +
                                std::to_string(x.phases.front().state.size()));
      }
    }
    for (int link : x.through_links) {
      if (link < 0 || link >= x.link_count()) {
        return core::make_error(where + "through_links: " + std::to_string(link) + " is not a link index 0.." +
                                std::to_string(x.link_count() - 1));
      }
    }
  }
  return core::Ok{};
}

}  // namespace vil::spat
