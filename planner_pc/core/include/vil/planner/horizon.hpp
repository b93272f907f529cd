#pragma once

namespace vil::planner {

constexpr int kHorizonSteps = 50;     // paper: 50 waypoints
constexpr double kHorizonDt_s = 0.1;  // paper: 0.1 s apart, 5 s horizon

}  // namespace vil::planner
