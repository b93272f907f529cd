#include <gtest/gtest.h>

#include "vil/config/config_reader.hpp"
#include "vil/twin/corridor_world.hpp"

using vil::twin::CorridorWorld;

namespace {
vil::twin::Scenario load(const std::string& name) {
  auto r = vil::config::ConfigReader::from_file(std::string(VIL_DEPLOY_DIR) + "/scenarios/" + name);
  EXPECT_TRUE(r.ok());
  auto sc = vil::twin::read_scenario(r.value());
  EXPECT_TRUE(r.value().finish().ok());
  return sc;
}
}  // namespace

TEST(CorridorWorld, ShippedScenariosAreValid) {
  const auto def = load("default.yaml");
  EXPECT_DOUBLE_EQ(def.route_length_m, 4000.0);
  EXPECT_EQ(def.lane_count, 2);
  EXPECT_EQ(def.signals.size(), 8u);
  const auto sh = load("short.yaml");
  EXPECT_EQ(sh.signals.size(), 2u);
}

TEST(CorridorWorld, SameSeedSameTrafficDifferentSeedDifferentTraffic) {
  const auto sc = load("short.yaml");
  CorridorWorld a(sc, 7);
  CorridorWorld b(sc, 7);
  CorridorWorld c(sc, 8);
  for (int i = 0; i < 100; ++i) {
    a.step(0.1);
    b.step(0.1);
    c.step(0.1);
  }
  bool any_different = false;
  for (std::size_t i = 0; i < a.traffic().size(); ++i) {
    EXPECT_EQ(a.traffic()[i].s_m, b.traffic()[i].s_m);
    any_different = any_different || a.traffic()[i].s_m != c.traffic()[i].s_m;
  }
  EXPECT_TRUE(any_different);
}

TEST(CorridorWorld, TrafficSpeedsStayWithinTheScenarioRange) {
  const auto sc = load("default.yaml");
  CorridorWorld w(sc, 3);
  for (const auto& v : w.traffic()) {
    EXPECT_GE(v.speed_mps, sc.traffic_speed_min_mps);
    EXPECT_LE(v.speed_mps, sc.traffic_speed_max_mps);
    EXPECT_GE(v.s_m, 0.0);
    EXPECT_LT(v.s_m, sc.route_length_m);
  }
}
