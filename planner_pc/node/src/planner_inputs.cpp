#include "planner_inputs.hpp"

#include <cmath>

namespace vil::planner_node {

namespace {

vp::TurnSignal to_turn_signal(msg::TurnSignal s) {
  switch (s) {
    case msg::TURN_SIGNAL_LEFT: return vp::TurnSignal::kLeft;
    case msg::TURN_SIGNAL_RIGHT: return vp::TurnSignal::kRight;
    case msg::TURN_SIGNAL_HAZARD: return vp::TurnSignal::kHazard;
    case msg::TURN_SIGNAL_NONE: break;
  }
  return vp::TurnSignal::kNone;
}

vp::LightPhase to_phase(msg::SignalPhase phase) {
  switch (phase) {
    case msg::PHASE_RED: return vp::LightPhase::kRed;
    case msg::PHASE_YELLOW: return vp::LightPhase::kYellow;
    case msg::PHASE_GREEN: return vp::LightPhase::kGreen;
    default: return vp::LightPhase::kUnknown;
  }
}

}  // namespace

void take_localization(const msg::Localization& m, vp::EgoObservation& ego) {
  ego.s_m = m.s_m();
  ego.speed_mps = m.speed_mps();
  ego.e_y_m = m.e_y_m();
  ego.e_psi_rad = m.e_psi_rad();
  ego.lane_index = m.lane_index();
}

void take_world(const msg::WorldVehicles& m, std::vector<vp::ObservedVehicle>& vehicles) {
  vehicles.resize(m.vehicles().size());
  for (std::size_t i = 0; i < m.vehicles().size(); ++i) {
    const auto& v = m.vehicles()[i];
    vehicles[i] = {v.lane_index(), v.s_m(),     v.lateral_offset_m(), v.speed_mps(),
                   v.length_m(),   v.width_m(), v.accel_mps2(),       to_turn_signal(v.turn_signal())};
  }
}

void take_spat(const msg::Spat& m, std::vector<vp::ObservedSignal>& signals) {
  signals.resize(m.signals().size());
  for (std::size_t i = 0; i < m.signals().size(); ++i) {
    const auto& s = m.signals()[i];
    auto& signal = signals[i];
    signal.stop_line_s_m = s.stop_line_s_m();
    signal.lane_indices.assign(s.lane_indices().begin(), s.lane_indices().end());
    signal.phase = s.available() ? to_phase(s.phase()) : vp::LightPhase::kUnknown;
    signal.remaining_s = s.remaining_s();
    signal.green_elapsed_s.reset();
    signal.next_phases.clear();
    if (!s.available()) continue;
    for (const auto& next : s.next_phases()) {
      signal.next_phases.push_back({to_phase(next.phase()), next.duration_s()});
    }
  }
}

bool take_route(const msg::RouteMap& m, vp::RoadProfile& road) {
  const auto& samples = m.samples();
  if (!(m.sample_spacing_m() > 0.0) || samples.empty()) return false;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (std::fabs(samples[k].s_m() - static_cast<double>(k) * m.sample_spacing_m()) > 1e-6) return false;
  }
  road.spacing_m = m.sample_spacing_m();
  road.curvature_1pm.resize(samples.size());
  road.lane_count.resize(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    road.curvature_1pm[k] = samples[k].curvature_1pm();
    road.lane_count[k] = samples[k].lane_count();
  }
  return true;
}

}  // namespace vil::planner_node
