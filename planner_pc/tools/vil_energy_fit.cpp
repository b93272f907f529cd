// vil-energy-fit: identifies c1, c2 of the energy stage cost (paper eq. 3) from
// logged (T_whl, v, P_tot), and validates the fit on a second file.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "vil/planner/energy_fit.hpp"

namespace {

std::optional<std::vector<vil::planner::PowerSample>> load(const std::string& path) {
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
  app.add_option("data", fit_path, "CSV with columns T_whl [N m], v [m/s], P_tot [W]")->required();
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
  std::printf("{\"c1\":%.6g,\"c2\":%.6g,\"fit\":{\"samples\":%zu,\"rmse_w\":%.6g,\"r_squared\":%.6g}", fit->model.c1,
              fit->model.c2, fit->quality.samples, fit->quality.rmse_w, fit->quality.r_squared);
  if (!validate_path.empty()) {
    const auto check = load(validate_path);
    if (!check) {
      return 2;
    }
    const auto q = vil::planner::evaluate_energy_model(fit->model, *check);
    std::printf(",\"validation\":{\"samples\":%zu,\"rmse_w\":%.6g,\"r_squared\":%.6g}", q.samples, q.rmse_w,
                q.r_squared);
  }
  std::printf("}\n");
  return 0;
}
