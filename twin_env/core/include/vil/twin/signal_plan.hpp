#pragma once

#include <array>
#include <string>
#include <vector>

namespace vil::twin {

enum class SignalPhase { kRed, kYellow, kGreen };

struct PhaseSpan {
  SignalPhase phase;
  double duration_s;
};

// A fixed-time signal programme for one signal group: green, yellow, red,
// repeating with the given cycle offset (time of the first green onset).
struct FixedTimeSignal {
  std::string intersection_id;
  int signal_group = 1;
  double stop_line_s_m = 0.0;
  std::vector<int> lane_indices;
  double green_s = 30.0;
  double yellow_s = 3.0;
  double red_s = 30.0;
  double offset_s = 0.0;

  double cycle_s() const { return green_s + yellow_s + red_s; }
};

struct SignalTiming {
  SignalPhase phase = SignalPhase::kRed;
  double remaining_s = 0.0;
  // The phases that follow the current one, in order, with full durations.
  std::array<PhaseSpan, 2> next{};
};

// Phase and remaining time of `signal` at time t_s (any t_s, also before the offset).
SignalTiming signal_timing_at(const FixedTimeSignal& signal, double t_s);

}  // namespace vil::twin
