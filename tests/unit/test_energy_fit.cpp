#include <gtest/gtest.h>

#include <random>

#include "vil/planner/energy_fit.hpp"

using namespace vil::planner;

namespace {
std::vector<PowerSample> synthetic(double c1, double c2, double noise_w, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> torque(-1500.0, 2000.0);
  std::uniform_real_distribution<double> speed(0.5, 16.0);
  std::normal_distribution<double> noise(0.0, noise_w);
  std::vector<PowerSample> out;
  for (int i = 0; i < 5000; ++i) {
    PowerSample s{torque(rng), speed(rng), 0.0};
    s.power_w = c1 * s.torque_nm * s.speed_mps + c2 * s.speed_mps + noise(rng);
    out.push_back(s);
  }
  return out;
}
}  // namespace

TEST(EnergyFit, RecoversKnownCoefficientsWithinOnePercentFromNoisyData) {
  const auto data = synthetic(4.47, 1522.23, 2000.0, 1);
  const auto fit = fit_energy_model(data);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->model.c1, 4.47, 0.01 * 4.47);
  EXPECT_NEAR(fit->model.c2, 1522.23, 0.01 * 1522.23);
  EXPECT_GT(fit->quality.r_squared, 0.9);
  EXPECT_NEAR(fit->quality.rmse_w, 2000.0, 100.0);
  const auto other = evaluate_energy_model(fit->model, synthetic(4.47, 1522.23, 2000.0, 2));
  EXPECT_NEAR(other.rmse_w, 2000.0, 100.0);
}

TEST(EnergyFit, NegativeUnconstrainedCoefficientIsClippedToZero) {
  // Data generated with c2 < 0: the constrained fit must return c2 = 0.
  const auto fit = fit_energy_model(synthetic(3.0, -800.0, 10.0, 3));
  ASSERT_TRUE(fit);
  EXPECT_GE(fit->model.c1, 0.0);
  EXPECT_EQ(fit->model.c2, 0.0);
}

TEST(EnergyFit, StandingDataCannotBeFitted) {
  EXPECT_FALSE(fit_energy_model({{0.0, 0.0, 100.0}, {10.0, 0.0, 200.0}}));
}

TEST(EnergyFit, CsvParsingNamesTheBadLineAndField) {
  std::string err;
  const auto ok = parse_power_csv("v,P_tot,T_whl\n10,15000,100\n5,8000,-20\n", &err);
  ASSERT_TRUE(ok) << err;
  ASSERT_EQ(ok->size(), 2u);
  EXPECT_DOUBLE_EQ((*ok)[0].torque_nm, 100.0);
  EXPECT_DOUBLE_EQ((*ok)[1].speed_mps, 5.0);
  EXPECT_FALSE(parse_power_csv("T_whl,v,P_tot\n1,2,3\n1,x,3\n", &err));
  EXPECT_NE(err.find("line 3: field v is not a number: 'x'"), std::string::npos) << err;
  EXPECT_FALSE(parse_power_csv("a,b\n", &err));
  EXPECT_NE(err.find("T_whl, v and P_tot"), std::string::npos) << err;
}
