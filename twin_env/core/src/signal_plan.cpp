#include "vil/twin/signal_plan.hpp"

#include <cmath>

namespace vil::twin {

SignalTiming signal_timing_at(const FixedTimeSignal& signal, double t_s) {
  const double cycle = signal.cycle_s();
  double into = std::fmod(t_s - signal.offset_s, cycle);
  if (into < 0.0) {
    into += cycle;
  }
  const PhaseSpan green{SignalPhase::kGreen, signal.green_s};
  const PhaseSpan yellow{SignalPhase::kYellow, signal.yellow_s};
  const PhaseSpan red{SignalPhase::kRed, signal.red_s};
  SignalTiming timing;
  if (into < signal.green_s) {
    timing = {SignalPhase::kGreen, signal.green_s - into, {yellow, red}};
  } else if (into < signal.green_s + signal.yellow_s) {
    timing = {SignalPhase::kYellow, signal.green_s + signal.yellow_s - into, {red, green}};
  } else {
    timing = {SignalPhase::kRed, cycle - into, {green, yellow}};
  }
  return timing;
}

}  // namespace vil::twin
