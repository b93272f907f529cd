#include "vil/planner/energy_fit.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace vil::planner {

FitQuality evaluate_energy_model(const EnergyModel& model, const std::vector<PowerSample>& samples) {
  FitQuality q;
  q.samples = samples.size();
  if (samples.empty()) {
    return q;
  }
  double mean = 0.0;
  for (const auto& s : samples) {
    mean += s.power_w;
  }
  mean /= static_cast<double>(samples.size());
  double ss_res = 0.0;
  double ss_tot = 0.0;
  for (const auto& s : samples) {
    const double r = model.stage_power_w(s.torque_nm, s.speed_mps) - s.power_w;
    ss_res += r * r;
    ss_tot += (s.power_w - mean) * (s.power_w - mean);
  }
  q.rmse_w = std::sqrt(ss_res / static_cast<double>(samples.size()));
  q.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 0.0;
  return q;
}

std::optional<EnergyFit> fit_energy_model(const std::vector<PowerSample>& samples) {
  // Normal equations with regressors a = T v and b = v.
  double aa = 0.0, ab = 0.0, bb = 0.0, ap = 0.0, bp = 0.0;
  for (const auto& s : samples) {
    const double a = s.torque_nm * s.speed_mps;
    const double b = s.speed_mps;
    aa += a * a;
    ab += a * b;
    bb += b * b;
    ap += a * s.power_w;
    bp += b * s.power_w;
  }
  if (samples.size() < 2 || aa <= 0.0 || bb <= 0.0) {
    return std::nullopt;
  }
  std::vector<EnergyModel> candidates;
  const double det = aa * bb - ab * ab;
  if (std::fabs(det) > 1e-12 * aa * bb) {
    const double c1 = (ap * bb - ab * bp) / det;
    const double c2 = (aa * bp - ab * ap) / det;
    if (c1 >= 0.0 && c2 >= 0.0) {
      candidates.push_back({c1, c2});
    }
  }
  if (candidates.empty()) {
    candidates.push_back({std::max(0.0, ap / aa), 0.0});
    candidates.push_back({0.0, std::max(0.0, bp / bb)});
  }
  EnergyFit best;
  bool have = false;
  for (const auto& m : candidates) {
    const auto q = evaluate_energy_model(m, samples);
    if (!have || q.rmse_w < best.quality.rmse_w) {
      best = {m, q};
      have = true;
    }
  }
  return best;
}

std::optional<std::vector<PowerSample>> parse_power_csv(const std::string& text, std::string* error) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) {
    *error = "empty CSV";
    return std::nullopt;
  }
  int col_t = -1, col_v = -1, col_p = -1;
  {
    std::istringstream header(line);
    std::string name;
    for (int i = 0; std::getline(header, name, ','); ++i) {
      while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
      if (name == "T_whl") col_t = i;
      if (name == "v") col_v = i;
      if (name == "P_tot") col_p = i;
    }
  }
  if (col_t < 0 || col_v < 0 || col_p < 0) {
    *error = "header must name the columns T_whl, v and P_tot, got '" + line + "'";
    return std::nullopt;
  }
  std::vector<PowerSample> out;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty() || line == "\r") {
      continue;
    }
    std::vector<std::string> fields;
    std::istringstream row(line);
    std::string f;
    while (std::getline(row, f, ',')) fields.push_back(f);
    const auto field = [&](int col, const char* name, double& value) {
      if (col >= static_cast<int>(fields.size())) {
        *error = "line " + std::to_string(line_no) + ": missing field " + name;
        return false;
      }
      char* end = nullptr;
      value = std::strtod(fields[static_cast<std::size_t>(col)].c_str(), &end);
      if (end == fields[static_cast<std::size_t>(col)].c_str() || !std::isfinite(value)) {
        *error = "line " + std::to_string(line_no) + ": field " + name + " is not a number: '" +
                 fields[static_cast<std::size_t>(col)] + "'";
        return false;
      }
      return true;
    };
    PowerSample s;
    if (!field(col_t, "T_whl", s.torque_nm) || !field(col_v, "v", s.speed_mps) || !field(col_p, "P_tot", s.power_w)) {
      return std::nullopt;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace vil::planner
