#pragma once

#include <string>

namespace vil::front {

struct LatencyArgs {
  double duration_s = 60.0;
  double baseline_s = 0.0;  // ping-pong and cyclictest beside the stack (same load); 0: all of its run after settling
  std::string transport = "shm";
  bool three_computers = false;  // laptop / rugged-pc / mabx namespaces, DDS over UDP
  std::string dir;               // the processes' metrics, logs, cyclictest's output
  std::string json;              // default: DIR/latency.json
  std::string png;               // default: DIR/latency.png
  int domain = 88;
  // 1..98: the stack and the ping-pong SCHED_FIFO at it, the actuator unit and cyclictest at it + 1.
  int sched_fifo_priority = 0;
  // The twin's scenario, relative to deploy/. Its route must outlast the run:
  // the twin ends the run where the ego's route ends.
  std::string scenario = "scenarios/short.yaml";
  // DDS Security's PKI (deploy/security/make_pki.sh): the stack is measured
  // twice, unsecured into DIR/plain and secured into DIR/secure, and
  // DIR/security_cost.json sets their figures side by side (security_cost.hpp).
  std::string secure_dir;
};

// Runs the stack in real time and, beside it under the same load, the two
// baselines (raw Fast DDS ping-pong with the closed loop's types, QoS and
// transport; cyclictest at the actuator loop's period), and reports every figure with its ratio to
// its baseline (deploy/tools/latency_report.py). A stack process that ends
// before the run does fails the measurement: no report is written. With
// secure_dir, the stack is measured unsecured and secured, one after the other.
int cmd_latency(const LatencyArgs& args);

}  // namespace vil::front
