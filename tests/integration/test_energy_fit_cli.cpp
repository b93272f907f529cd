// vil-energy-fit end to end: CSV in, coefficients and validation figures out.
#include <gtest/gtest.h>

#include <fstream>

#include "process_helpers.hpp"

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
}  // namespace

TEST(EnergyFitCli, PrintsCoefficientsAndValidation) {
  const auto fit = write_csv("fit", 4.47, 1522.23);
  const auto check = write_csv("check", 4.0, 1500.0);
  const auto r = run_command(bin("vil-energy-fit") + " " + fit + " --validate " + check, 30);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"c1\":4.47"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"c2\":1522.23"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"validation\":{\"samples\":400"), std::string::npos) << r.output;
}

TEST(EnergyFitCli, BadCsvIsRefusedWithTheLine) {
  const auto path = vil::test::temp_file("bad", ".csv");
  std::ofstream(path) << "T_whl,v,P_tot\n1,2,3\n1,2,oops\n";
  const auto r = run_command(bin("vil-energy-fit") + " " + path, 30);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("line 3: field P_tot is not a number: 'oops'"), std::string::npos) << r.output;
}
