#pragma once

// The samples of a recorded run that more than one measurement reads, in
// the route frame: plain values, no DDS.

#include <string>

namespace vil::front {

// A full stop: speed below kStopSpeedMps for at least kStopMinS.
constexpr double kStopSpeedMps = 0.5;
constexpr double kStopMinS = 1.0;

struct EgoSample {
  double t_s = 0.0, s_m = 0.0, speed_mps = 0.0;
  int lane_index = 0;
  double e_y_m = 0.0;         // from the centre of lane_index
  bool keeping_lane = false;  // the plan in force then was a lane-keeping one
};

struct NeighbourSample {  // a surrounding vehicle at time t_s, route frame
  double t_s = 0.0, s_m = 0.0, length_m = 0.0;
  int lane_index = 0;
  double speed_mps = 0.0;
  int id = 0;  // the same vehicle has the same id throughout a run
};

struct SignalInterval {
  std::string signal;
  double stop_line_s_m = 0.0;
  std::string phase;
  double start_s = 0.0, end_s = 0.0;
};
// A full stop of the ego: from when its speed fell below kStopSpeedMps to
// when it rose again (or the run ended), where it came to rest.
struct FullStop {
  double t_s = 0.0, end_s = 0.0, s_m = 0.0;
  int lane_index = 0;
};

}  // namespace vil::front
