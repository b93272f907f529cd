#include <gtest/gtest.h>

#include "vil/config/config_reader.hpp"
#include "vil/twin/scenario.hpp"

namespace {

const std::string kHead =
    "name: t\nnetwork: maps/site.net.xml.gz\ndemand: d.rou.xml\nadditional: []\nsumo_step_s: 0.1\n"
    "warmup_s: 0\nroute_length_m: 500\nintersections: []\n";

struct Read {
  vil::twin::Scenario scenario;
  vil::core::Status status;
};

Read read(const std::string& ego) {
  auto reader = vil::config::ConfigReader::from_string(kHead + "ego: {" + ego +
                                                           "type: ego, start_s_m: 20, lane: 0, "
                                                           "speed_mps: 10}\n",
                                                       "/sites/a/scenario.yaml");
  auto sc = vil::twin::read_scenario(reader);
  return {sc, reader.finish()};
}

}  // namespace

TEST(Scenario, ANetworkFileIsNamedByPathFromTheScenariosFolder) {
  const auto r = read("route: r1, ");
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  EXPECT_TRUE(r.scenario.network_is_file());
  EXPECT_EQ(r.scenario.dir, "/sites/a");
  EXPECT_EQ(r.scenario.ego.route_id, "r1");
}

TEST(Scenario, TheEgosRouteIsItsEdgesOrItsEnds) {
  const auto edges = read("edges: [a, b, c], ");
  ASSERT_TRUE(edges.status.ok()) << edges.status.error().message;
  EXPECT_EQ(edges.scenario.ego.edges, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(edges.scenario.ego.route_id, vil::twin::kEgoRouteId);
  const auto ends = read("from: a, to: c, ");
  ASSERT_TRUE(ends.status.ok()) << ends.status.error().message;
  EXPECT_EQ(ends.scenario.ego.from_edge, "a");
  EXPECT_EQ(ends.scenario.ego.to_edge, "c");
}

TEST(Scenario, ARouteNamedTwiceOrNotAtAllOrEmptyIsRefused) {
  for (const std::string ego : {"route: r1, edges: [a], ", "", "edges: [], "}) {
    const auto r = read(ego);
    ASSERT_FALSE(r.status.ok()) << ego;
    EXPECT_NE(r.status.error().message.find("ego."), std::string::npos) << r.status.error().message;
  }
}

TEST(Scenario, AFolderOfPlainXmlIsNotAFile) {
  vil::twin::Scenario sc;
  sc.network = "corridor_4km";
  EXPECT_FALSE(sc.network_is_file());
  sc.network = "x.net.xml";
  EXPECT_TRUE(sc.network_is_file());
}
