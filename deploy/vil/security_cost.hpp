#pragma once

// What DDS Security costs, per topic: the same stack measured twice by
// `vil latency --secure PKI`, unsecured and secured, its latency figures
// side by side. Written by vil latency (DIR/security_cost.json); read by
// its tests.

#include <string>
#include <vector>

#include "vil/artifacts/node_metrics.hpp"
#include "vil/core/result.hpp"

namespace vil::front {

struct SecurityCostRow {
  std::string process;  // the reader's
  std::string item;     // a topic, or "chain NAME"
  std::uint64_t plain_samples = 0, secure_samples = 0;
  double plain_p50_us = 0.0, plain_p99_us = 0.0;
  double secure_p50_us = 0.0, secure_p99_us = 0.0;
};

struct SecurityCost {
  std::string plain_dir, secure_dir;  // each pass's metrics and report
  std::vector<SecurityCostRow> rows;
};

// Pairs each (process, topic) and each chain that both passes measured.
SecurityCost security_cost(const std::vector<artifacts::NodeMetrics>& plain,
                           const std::vector<artifacts::NodeMetrics>& secure);

core::Status write_security_cost(const std::string& path, const SecurityCost& cost);
core::Result<SecurityCost> read_security_cost(const std::string& path);
// The rows as a table for people.
std::string security_cost_table(const SecurityCost& cost);

}  // namespace vil::front
