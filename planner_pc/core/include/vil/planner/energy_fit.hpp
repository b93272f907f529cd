#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vil/planner/vehicle_params.hpp"

namespace vil::planner {

struct PowerSample {
  double torque_nm = 0.0;  // T_whl
  double speed_mps = 0.0;  // v
  double power_w = 0.0;    // P_tot: fuel power + battery V*I
};

struct FitQuality {
  double rmse_w = 0.0;
  double r_squared = 0.0;
  std::size_t samples = 0;
};

struct EnergyFit {
  EnergyModel model;
  FitQuality quality;
};

// Paper eq. 3: min sum (c1 T v + c2 v - P)^2 s.t. c1, c2 >= 0. With two
// unknowns the KKT conditions are enumerated exactly: the unconstrained
// solution if it is non-negative, else the better of the two one-sided fits.
std::optional<EnergyFit> fit_energy_model(const std::vector<PowerSample>& samples);

FitQuality evaluate_energy_model(const EnergyModel& model, const std::vector<PowerSample>& samples);

// Parses CSV with a header naming the columns T_whl, v and P_tot (any order,
// extra columns ignored). Errors name the line and the field.
std::optional<std::vector<PowerSample>> parse_power_csv(const std::string& text, std::string* error);

}  // namespace vil::planner
