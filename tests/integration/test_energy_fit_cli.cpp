// vil-energy-fit end to end: CSV in, coefficients and validation figures out.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "actuator.h"
#include "process_helpers.hpp"
#include "vehicle.h"
#include "vil/dds/cdr.hpp"
#include "vil/recording/recording.hpp"

using vil::test::bin;
using vil::test::run_command;

namespace {
std::string write_csv(const std::string& tag, double c1, double c2) {
  const auto path = vil::test::temp_file(tag, ".csv");
  std::ofstream out(path);
  out << "t_s,T_whl,v,P_tot\n";
  for (int i = 0; i < 400; ++i) {
    const double t = -800.0 + 7.0 * i;
    const double v = 1.0 + (i % 37) * 0.4;
    out << i * 0.1 << "," << t << "," << v << "," << c1 * t * v + c2 * v << "\n";
  }
  return path;
}
// The coefficients to six significant digits: the fit is of noisy samples.
constexpr double kSixDigits = 5e-6;

// The JSON line the tool prints (its last line of output).
nlohmann::json printed_json(const std::string& output) {
  const auto start = output.rfind("\n{");
  return nlohmann::json::parse(output.substr(start == std::string::npos ? 0 : start + 1));
}
}  // namespace

TEST(EnergyFitCli, PrintsCoefficientsAndValidation) {
  const auto fit = write_csv("fit", 4.47, 1522.23);
  const auto check = write_csv("check", 4.0, 1500.0);
  const auto r = run_command(bin("vil-energy-fit") + " " + fit + " --validate " + check, 30);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto out = printed_json(r.output);
  EXPECT_NEAR(out.at("c1").get<double>(), 4.47, 4.47 * kSixDigits) << r.output;
  EXPECT_NEAR(out.at("c2").get<double>(), 1522.23, 1522.23 * kSixDigits) << r.output;
  EXPECT_EQ(out.at("validation").at("samples").get<int>(), 400) << r.output;
}

TEST(EnergyFitCli, BadCsvIsRefusedWithTheLine) {
  const auto path = vil::test::temp_file("bad", ".csv");
  std::ofstream(path) << "T_whl,v,P_tot\n1,2,3\n1,2,oops\n";
  const auto r = run_command(bin("vil-energy-fit") + " " + path, 30);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("line 3: field P_tot is not a number: 'oops'"), std::string::npos) << r.output;
}

TEST(EnergyFitCli, FitsFromARecordingOfStateTorqueAndEnergyTopics) {
  const auto db = vil::test::temp_file("energy", ".db");
  vil::test::remove_recording(db);
  {
    auto w = vil::recording::RecordingWriter::create(db);
    ASSERT_TRUE(w.ok()) << w.error().message;
    const int status_id = w.value()->add_topic("actuator/status", "vil::msg::ActuatorStatus").value();
    const int state_id = w.value()->add_topic("vehicle/state", "vil::msg::VehicleState").value();
    const int energy_id = w.value()->add_topic("energy/measurement", "vil::msg::EnergyMeasurement").value();
    for (std::uint64_t i = 1; i <= 300; ++i) {
      const double torque = -900.0 + 6.0 * static_cast<double>(i);
      const double speed = 1.0 + static_cast<double>(i % 29) * 0.5;
      vil::msg::ActuatorStatus status;
      status.wheel_torque_request_nm(torque);
      vil::msg::VehicleState state;
      state.speed_mps(speed);
      vil::msg::EnergyMeasurement energy;
      energy.fuel_power_w(0.7 * (4.47 * torque * speed + 1522.23 * speed));
      energy.battery_power_w(0.3 * (4.47 * torque * speed + 1522.23 * speed));
      const auto stamp = static_cast<std::int64_t>(i) * 100'000'000;
      ASSERT_TRUE(w.value()->write(status_id, "vil-actuator", i, stamp, stamp, vil::dds::to_cdr(status)).ok());
      ASSERT_TRUE(w.value()->write(state_id, "vil-actuator", i, stamp, stamp, vil::dds::to_cdr(state)).ok());
      ASSERT_TRUE(w.value()->write(energy_id, "vil-actuator", i, stamp, stamp, vil::dds::to_cdr(energy)).ok());
    }
  }
  const auto r = run_command(bin("vil-energy-fit") + " " + db, 30);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto out = printed_json(r.output);
  EXPECT_NEAR(out.at("c1").get<double>(), 4.47, 4.47 * kSixDigits) << r.output;
  EXPECT_NEAR(out.at("c2").get<double>(), 1522.23, 1522.23 * kSixDigits) << r.output;
  EXPECT_EQ(out.at("fit").at("samples").get<int>(), 300) << r.output;
  vil::test::remove_recording(db);
}
