// vil-energy-fit: identifies c1, c2 of the energy stage cost (paper eq. 2, by eq. 3) from
// logged (T_whl, v, P_tot), and validates the fit on a second file.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "actuator.h"
#include "vehicle.h"
#include "vil/dds/cdr.hpp"
#include "vil/dds/topics.hpp"
#include "vil/planner/energy_fit.hpp"
#include "vil/recording/recording.hpp"

namespace {

// From a recording: each energy/measurement sample (P_tot = fuel power +
// battery V*I) paired with the newest wheel-torque request (actuator/status)
// and speed (vehicle/state) recorded before it.
std::optional<std::vector<vil::planner::PowerSample>> load_recording(const std::string& path) {
  auto reader = vil::recording::RecordingReader::open(path);
  if (!reader) {
    std::fprintf(stderr, "vil-energy-fit: %s\n", reader.error().message.c_str());
    return std::nullopt;
  }
  std::vector<vil::planner::PowerSample> out;
  double torque = 0.0, speed = 0.0;
  bool have_torque = false, have_speed = false;
  vil::msg::ActuatorStatus status;
  vil::msg::VehicleState state;
  vil::msg::EnergyMeasurement energy;
  auto ok = reader.value()->for_each("", [&](const vil::recording::RecordedSample& s) {
    if (s.topic == vil::dds::topic::kActuatorStatus && vil::dds::from_cdr(s.data, status)) {
      torque = status.wheel_torque_request_nm();
      have_torque = true;
    } else if (s.topic == vil::dds::topic::kVehicleState && vil::dds::from_cdr(s.data, state)) {
      speed = state.speed_mps();
      have_speed = true;
    } else if (s.topic == vil::dds::topic::kEnergyMeasurement && vil::dds::from_cdr(s.data, energy) && have_torque &&
               have_speed) {
      out.push_back({torque, speed, energy.fuel_power_w() + energy.battery_power_w()});
    }
    return true;
  });
  if (!ok) {
    std::fprintf(stderr, "vil-energy-fit: %s: %s\n", path.c_str(), ok.error().message.c_str());
    return std::nullopt;
  }
  return out;
}

bool is_recording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[16] = {};
  in.read(magic, sizeof magic);
  return std::string(magic, 15) == "SQLite format 3";
}

std::optional<std::vector<vil::planner::PowerSample>> load(const std::string& path) {
  if (is_recording(path)) {
    return load_recording(path);
  }
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "vil-energy-fit: cannot open '%s'\n", path.c_str());
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::string error;
  auto samples = vil::planner::parse_power_csv(ss.str(), &error);
  if (!samples) {
    std::fprintf(stderr, "vil-energy-fit: %s: %s\n", path.c_str(), error.c_str());
  }
  return samples;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vil-energy-fit: non-negative least squares for the energy model l_e = c1 T_whl v + c2 v"};
  std::string fit_path;
  std::string validate_path;
  app.add_option("data", fit_path, "a vil recording (SQLite) or CSV with columns T_whl [N m], v [m/s], P_tot [W]")
      ->required();
  app.add_option("--validate", validate_path, "second CSV to validate the fit on");
  CLI11_PARSE(app, argc, argv);
  const auto samples = load(fit_path);
  if (!samples) {
    return 2;
  }
  const auto fit = vil::planner::fit_energy_model(*samples);
  if (!fit) {
    std::fprintf(stderr, "vil-energy-fit: %s: not enough informative samples (need moving data)\n", fit_path.c_str());
    return 2;
  }
  const auto quality = [](const vil::planner::FitQuality& q) {
    return nlohmann::ordered_json{{"samples", q.samples}, {"rmse_w", q.rmse_w}, {"r_squared", q.r_squared}};
  };
  nlohmann::ordered_json out{{"c1", fit->model.c1}, {"c2", fit->model.c2}, {"fit", quality(fit->quality)}};
  if (!validate_path.empty()) {
    const auto check = load(validate_path);
    if (!check) {
      return 2;
    }
    out["validation"] = quality(vil::planner::evaluate_energy_model(fit->model, *check));
  }
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
