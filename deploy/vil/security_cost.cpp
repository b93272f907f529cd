#include "security_cost.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "vil/artifacts/json_file.hpp"

namespace vil::front {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SecurityCostRow, process, item, plain_samples, secure_samples, plain_p50_us,
                                   plain_p99_us, secure_p50_us, secure_p99_us)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SecurityCost, plain_dir, secure_dir, rows)

namespace {

const artifacts::NodeMetrics* process_in(const std::vector<artifacts::NodeMetrics>& pass, const std::string& process) {
  for (const auto& m : pass) {
    if (m.process == process) return &m;
  }
  return nullptr;
}

SecurityCostRow row_of(const std::string& process, const std::string& item, const artifacts::HistogramRecord& plain,
                       const artifacts::HistogramRecord& secure) {
  return {process,
          item,
          plain.summary.count,
          secure.summary.count,
          plain.summary.p50_us,
          plain.summary.p99_us,
          secure.summary.p50_us,
          secure.summary.p99_us};
}

}  // namespace

SecurityCost security_cost(const std::vector<artifacts::NodeMetrics>& plain,
                           const std::vector<artifacts::NodeMetrics>& secure) {
  SecurityCost cost;
  for (const auto& p : plain) {
    const auto* s = process_in(secure, p.process);
    if (s == nullptr) continue;
    for (const auto& topic : p.topics) {
      const auto* other = s->topic(topic.topic);
      // A topic with no sample from another process in either pass (operator/request) has no figure.
      if (other != nullptr && topic.latency.summary.count + other->latency.summary.count > 0)
        cost.rows.push_back(row_of(p.process, topic.topic, topic.latency, other->latency));
    }
    for (const auto& chain : p.chains) {
      for (const auto& other : s->chains) {
        if (other.chain == chain.chain)
          cost.rows.push_back(row_of(p.process, "chain " + chain.chain, chain.latency, other.latency));
      }
    }
  }
  return cost;
}

core::Status write_security_cost(const std::string& path, const SecurityCost& cost) {
  return artifacts::write_json_file(path, nlohmann::json(cost));
}

core::Result<SecurityCost> read_security_cost(const std::string& path) {
  return artifacts::read_json_file<SecurityCost>(path, "security cost report");
}

std::string security_cost_table(const SecurityCost& cost) {
  std::string out = fmt::format("{:<13} {:<26} {:>9} {:>9} {:>9} {:>9} {:>7}\n", "reader", "topic", "p50 [us]",
                                "secure", "p99 [us]", "secure", "p99 x");
  for (const auto& r : cost.rows) {
    const double ratio = r.plain_p99_us > 0.0 ? r.secure_p99_us / r.plain_p99_us : 0.0;
    out += fmt::format("{:<13} {:<26} {:>9.1f} {:>9.1f} {:>9.1f} {:>9.1f} {:>7.2f}\n", r.process, r.item,
                       r.plain_p50_us, r.secure_p50_us, r.plain_p99_us, r.secure_p99_us, ratio);
  }
  return out;
}

}  // namespace vil::front
