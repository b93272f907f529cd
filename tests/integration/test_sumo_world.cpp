// The SUMO twin against real SUMO (libsumo in this process, libtraci to a
// `sumo` child): the shipped networks, determinism per seed, SPaT against
// SUMO's own light states, and traffic reacting to the ego.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "vil/config/config_reader.hpp"
#include "vil/spat/signal_plan_file.hpp"
#include "vil/twin/sumo_world.hpp"

using vil::twin::Scenario;
using vil::twin::SumoWorld;

namespace {

Scenario load_scenario(const std::string& name, double warmup_s) {
  auto r = vil::config::ConfigReader::from_file(std::string(VIL_DEPLOY_DIR) + "/scenarios/" + name);
  EXPECT_TRUE(r.ok());
  Scenario sc = vil::twin::read_scenario(r.value());
  EXPECT_TRUE(r.value().finish().ok());
  sc.warmup_s = warmup_s;
  return sc;
}

std::unique_ptr<SumoWorld> open_world(const Scenario& sc, std::uint64_t seed, const std::string& backend = "libsumo") {
  vil::twin::SumoLaunch launch;
  launch.backend = backend;
  if (backend == "libtraci") {
    launch.binary = "sumo";
  }
  launch.args =
      vil::twin::sumo_options(sc, {seed, 1.0}, std::string(VIL_DEPLOY_DIR) + "/scenarios", VIL_SCENARIO_BUILD_DIR);
  auto sumo = vil::twin::open_sumo(launch);
  EXPECT_TRUE(sumo.ok()) << sumo.error().message;
  if (!sumo.ok()) {
    return nullptr;
  }
  auto world = SumoWorld::start(sc, std::move(sumo.value()), {});
  EXPECT_TRUE(world.ok()) << world.error().message;
  return world.ok() ? std::move(world.value()) : nullptr;
}

// Drives the ego at a constant speed in its lane and returns what the world reported, step by step.
std::string drive(SumoWorld& world, int steps, double speed_mps) {
  std::ostringstream trace;
  double s = world.scenario().ego.start_s_m;
  const double y = (world.scenario().ego.lane + 0.5) * world.frame().lane_width_m;
  for (int k = 0; k < steps; ++k) {
    s += speed_mps * world.step_s();
    world.set_ego_pose(s, y, 0.0);
    EXPECT_TRUE(world.step().ok());
    for (const auto& v : world.vehicles()) {
      trace << v.id << ':' << v.lane_index << ':' << std::lround(v.s_m * 100) << ':' << std::lround(v.speed_mps * 100)
            << ' ';
    }
    trace << '\n';
  }
  return trace.str();
}

}  // namespace

TEST(SumoWorld, DefaultNetworkIsA4kmTwoLaneCorridorWithEightSignalizedIntersections) {
  auto world = open_world(load_scenario("default.yaml", 0.0), 1);
  ASSERT_TRUE(world);
  EXPECT_EQ(world->frame().lane_count, 2);
  EXPECT_DOUBLE_EQ(world->frame().lane_width_m, 3.5);
  auto edges = world->sumo().route_edges("ego_route");
  ASSERT_TRUE(edges.ok());
  auto last = world->sumo().lane_shape_xy(edges.value().back() + "_0");
  ASSERT_TRUE(last.ok());
  const double corridor_m =
      world->frame().lane0_centre.project({last.value()[last.value().size() - 2], last.value().back()}).s_m;
  EXPECT_GE(corridor_m, 4000.0);
  EXPECT_LE(corridor_m, 4300.0);
  for (const auto& e : edges.value()) {
    auto n = world->sumo().lane_count(e);
    ASSERT_TRUE(n.ok());
    EXPECT_EQ(n.value(), 2) << e;
  }
  std::set<std::string> intersections;
  double previous_stop_line = 0.0;
  for (const auto& s : world->signals()) {
    intersections.insert(s.intersection->id);
    EXPECT_GT(s.stop_line_s_m, previous_stop_line) << s.intersection->id;
    previous_stop_line = s.stop_line_s_m;
    EXPECT_EQ(s.group.lane_indices, (std::vector<int>{0, 1})) << s.intersection->id;
  }
  EXPECT_GE(intersections.size(), 8u);
  auto lights = world->sumo().traffic_lights();
  ASSERT_TRUE(lights.ok());
  EXPECT_GE(lights.value().size(), 8u);
}

// vil-rsu broadcasts signal_plan.yaml; the twin's lights run SUMO's programme:
// they must be the same plan, phase by phase, and the through links the same.
TEST(SumoWorld, RoadsideUnitPlanIsSumosProgrammeForEveryLight) {
  for (const auto& [scenario, network] :
       {std::pair<std::string, std::string>{"default.yaml", "corridor_4km"}, {"short.yaml", "corridor_1km"}}) {
    auto file = vil::config::ConfigReader::from_file(std::string(VIL_DEPLOY_DIR) + "/scenarios/" + network +
                                                     "/signal_plan.yaml");
    ASSERT_TRUE(file.ok());
    const auto plan = vil::spat::read_signal_plan(file.value());
    ASSERT_TRUE(file.value().finish().ok());
    ASSERT_TRUE(vil::spat::check_signal_plan(plan).ok());
    auto world = open_world(load_scenario(scenario, 0.0), 1);
    ASSERT_TRUE(world);
    ASSERT_EQ(plan.intersections.size(), world->scenario().intersections.size()) << network;
    for (const auto& x : plan.intersections) {
      auto phases = world->sumo().programme(x.tls_id);
      ASSERT_TRUE(phases.ok()) << x.tls_id;
      ASSERT_EQ(phases.value().size(), x.phases.size()) << x.tls_id;
      for (std::size_t k = 0; k < x.phases.size(); ++k) {
        EXPECT_DOUBLE_EQ(phases.value()[k].duration_s, x.phases[k].duration_s) << x.tls_id << " phase " << k;
        EXPECT_EQ(phases.value()[k].state, x.phases[k].state) << x.tls_id << " phase " << k;
      }
    }
    for (const auto& s : world->signals()) {
      const auto* x = plan.find(s.intersection->tls_id);
      ASSERT_NE(x, nullptr);
      EXPECT_EQ(x->through_links.at(0) + 1, s.group.signal_group) << s.intersection->tls_id;
    }
  }
}

TEST(SumoWorld, ShortNetworkIsAbout1kmWithTwoSignalizedIntersections) {
  auto world = open_world(load_scenario("short.yaml", 0.0), 1);
  ASSERT_TRUE(world);
  EXPECT_EQ(world->frame().lane_count, 2);
  EXPECT_EQ(world->signals().size(), 2u);
  EXPECT_LT(world->signals().back().stop_line_s_m, world->scenario().route_length_m);
}

TEST(SumoWorld, SameSeedGivesTheSameTrafficAndAnotherSeedDoesNot) {
  const auto sc = load_scenario("short.yaml", 60.0);
  std::string a, b, c;
  {
    auto w = open_world(sc, 5);
    ASSERT_TRUE(w);
    a = drive(*w, 300, 8.0);
  }
  {
    auto w = open_world(sc, 5);
    ASSERT_TRUE(w);
    b = drive(*w, 300, 8.0);
  }
  {
    auto w = open_world(sc, 6);
    ASSERT_TRUE(w);
    c = drive(*w, 300, 8.0);
  }
  EXPECT_GT(a.size(), 3000u) << "expected traffic around the ego";
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SumoWorld, LibtraciBackendSeesTheSameTrafficAsLibsumo) {
  const auto sc = load_scenario("short.yaml", 30.0);
  std::string in_process, over_traci;
  {
    auto w = open_world(sc, 3, "libsumo");
    ASSERT_TRUE(w);
    in_process = drive(*w, 200, 8.0);
  }
  {
    auto w = open_world(sc, 3, "libtraci");
    ASSERT_TRUE(w);
    over_traci = drive(*w, 200, 8.0);
  }
  EXPECT_GT(in_process.size(), 1000u);
  EXPECT_EQ(in_process, over_traci);
}

TEST(SumoWorld, SpatRemainingTimeMatchesSumoAtEveryStep) {
  auto world = open_world(load_scenario("short.yaml", 0.0), 2);
  ASSERT_TRUE(world);
  const std::size_t n_signals = world->signals().size();
  std::vector<std::vector<vil::twin::SignalTiming>> predicted(n_signals);
  std::vector<std::vector<vil::twin::SignalPhase>> observed(n_signals);
  const int steps = 4000;  // 400 s: several cycles of every light
  for (int k = 0; k < steps; ++k) {
    world->set_ego_pose(world->scenario().ego.start_s_m, 1.75, 0.0);  // the ego waits at the start
    ASSERT_TRUE(world->step().ok());
    for (std::size_t i = 0; i < n_signals; ++i) {
      const auto& s = world->signals()[i];
      auto state = world->sumo().link_states(s.intersection->tls_id);
      ASSERT_TRUE(state.ok());
      const auto colour = vil::twin::link_colour(state.value()[static_cast<std::size_t>(s.group.link_index)]);
      ASSERT_TRUE(colour.has_value());
      observed[i].push_back(*colour);
      predicted[i].push_back(s.timing);
    }
  }
  const double dt = world->step_s();
  int checked = 0;
  for (std::size_t i = 0; i < n_signals; ++i) {
    for (int k = 0; k < steps; ++k) {
      const auto& p = predicted[i][static_cast<std::size_t>(k)];
      ASSERT_EQ(p.phase, observed[i][static_cast<std::size_t>(k)]) << "signal " << i << " step " << k;
      // SUMO reports at time T the state that governed the step ending at T and
      // switches at the start of the next step: a light whose colour ends at
      // T + remaining still reports it at that time and the next colour one step later.
      const int change = k + static_cast<int>(std::lround(p.remaining_s / dt));
      if (change + 1 >= steps) {
        continue;
      }
      for (int j = k; j <= change; ++j) {
        ASSERT_EQ(observed[i][static_cast<std::size_t>(j)], p.phase) << "signal " << i << " changed early at " << j;
      }
      ASSERT_NE(observed[i][static_cast<std::size_t>(change + 1)], p.phase) << "signal " << i << " from step " << k;
      ASSERT_EQ(observed[i][static_cast<std::size_t>(change + 1)], p.next[0].phase) << "signal " << i << " step " << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 7000);
}

TEST(SumoWorld, TrafficWaitsBehindAStandingEgoAndNeverDrivesThroughIt) {
  auto world = open_world(load_scenario("short.yaml", 0.0), 4);
  ASSERT_TRUE(world);
  const double ego_s = 200.0;
  const double ego_length = 4.5;
  int waiting_steps = 0;
  for (int k = 0; k < 900; ++k) {
    world->set_ego_pose(ego_s, 1.75, 0.0);  // standing in lane 0, mid-block
    ASSERT_TRUE(world->step().ok());
    for (const auto& v : world->vehicles()) {
      if (v.lane_index != 0 || std::fabs(v.lateral_offset_m) > 0.5) {
        continue;
      }
      const double gap = ego_s - v.s_m;  // centre to centre
      ASSERT_FALSE(std::fabs(gap) < 0.5 * (ego_length + v.length_m)) << v.id << " overlaps the ego at step " << k;
      waiting_steps += gap > 0.0 && gap < 15.0 && v.speed_mps < 0.1 ? 1 : 0;
    }
  }
  EXPECT_GT(waiting_steps, 10) << "no vehicle waited behind the standing ego in lane 0";
  EXPECT_EQ(world->counters().ego_collisions, 0u);
}

// Seeds 6 and 10 of the default scenario once had the ego dropped onto a
// car (or just ahead of a faster one) at its entry point after the warm-up.
TEST(SumoWorld, EgoEntersOnlyWhereTheTrafficAroundItNeedNotBrakeHard) {
  double waited_s = 0.0;
  for (std::uint64_t seed : {6u, 10u}) {
    auto world = open_world(load_scenario("default.yaml", 600.0), seed);
    ASSERT_TRUE(world);
    waited_s += world->entry_wait_s();
    const double y = (world->scenario().ego.lane + 0.5) * world->frame().lane_width_m;
    double s = world->scenario().ego.start_s_m;
    for (int k = 0; k < 30; ++k) {
      s += world->scenario().ego.speed_mps * world->step_s();
      world->set_ego_pose(s, y, 0.0);
      ASSERT_TRUE(world->step().ok());
      for (const auto& v : world->vehicles()) {
        const double gap = std::fabs(v.s_m - s) - 0.5 * (4.5 + v.length_m);
        EXPECT_FALSE(v.lane_index == world->scenario().ego.lane && gap < 2.0)
            << "seed " << seed << ": " << v.id << " " << gap << " m from the ego at step " << k;
      }
    }
    EXPECT_EQ(world->counters().ego_collisions, 0u) << "seed " << seed;
    // Twin time starts when the ego enters; start() takes the first step.
    EXPECT_NEAR(world->time_s(), 31 * world->step_s(), 1e-9) << "seed " << seed;
  }
  EXPECT_GT(waited_s, 0.0) << "neither seed needed to wait for a gap: the test no longer covers the case";
}

// The planner's rule for a shared through/left lane relies on the world
// reporting SUMO's indicators: a left-turning car waiting in lane 1 shows its
// left blinker, a through car waiting there does not.
TEST(SumoWorld, WaitingLeftTurnersShowTheirLeftIndicatorAndThroughCarsDoNot) {
  auto world = open_world(load_scenario("short.yaml", 0.0), 2);
  ASSERT_TRUE(world);
  ASSERT_FALSE(world->signals().empty());
  const double ego_s = world->signals().front().stop_line_s_m - 120.0;  // the first light's queue in range
  int turners = 0, turners_blinking = 0, through = 0, through_blinking = 0;
  for (int k = 0; k < 3000; ++k) {
    world->set_ego_pose(ego_s, 1.75, 0.0);
    ASSERT_TRUE(world->step().ok());
    for (const auto& v : world->vehicles()) {
      if (v.lane_index != 1 || v.speed_mps > 0.1) continue;
      const bool blinking = v.turn_signal == vil::twin::TurnSignal::kLeft;
      const bool turner = v.id.rfind("left_", 0) == 0;
      turners += turner ? 1 : 0;
      turners_blinking += turner && blinking ? 1 : 0;
      through += turner ? 0 : 1;
      through_blinking += !turner && blinking ? 1 : 0;
    }
  }
  ASSERT_GT(turners, 50) << "no left-turner waited in lane 1: the test no longer covers the case";
  ASSERT_GT(through, 50);
  EXPECT_GT(turners_blinking, 0.9 * turners);
  EXPECT_LT(through_blinking, 0.1 * through);
}

// A real network (../shared/maps/bologna_acosta, named by path): the route
// frame follows Via Andrea Costa's curves and the ego can drive all of it.
TEST(SumoWorld, ARealNetworkNamedByPathGivesACurvedRouteTheEgoDrivesToItsEnd) {
  // The real networks live beside the repository (../shared/maps), as the J2735 vectors do.
  if (!std::filesystem::exists(std::string(VIL_DEPLOY_DIR) +
                               "/../../shared/maps/bologna_acosta/acosta_buslanes.net.xml")) {
    GTEST_SKIP() << "no ../shared/maps/bologna_acosta beside the repository";
  }

  auto world = open_world(load_scenario("bologna_acosta.yaml", 0.0), 1);
  ASSERT_TRUE(world);
  const auto& line = world->frame().lane0_centre;
  double driven_m = 0.0;
  for (const auto& piece : world->route_lanes().at(0)) driven_m += piece.length_m;
  EXPECT_GT(driven_m, 1300.0);
  EXPECT_NEAR(line.length_m(), driven_m, 0.02 * driven_m);
  EXPECT_EQ(world->frame().lane_count, 3);
  double most_curved = 0.0;
  for (double s = 0.0; s < line.length_m(); s += 1.0)
    most_curved = std::max(most_curved, std::fabs(line.curvature_1pm(s)));
  EXPECT_GT(most_curved, 0.005);
  ASSERT_EQ(world->signals().size(), 1u);
  EXPECT_GT(world->signals().front().stop_line_s_m, 100.0);
  EXPECT_LT(world->signals().front().stop_line_s_m, world->scenario().route_length_m);
  drive(*world, 1300, 10.0);
  EXPECT_TRUE(world->ego_finished());
}

// make_corridor.py's curved corridor: the route frame's curvature is each
// arc's own for lane 0 (5.25 m right of the street's line: outside the
// left arc, inside the right one) and the third lane is there only on the
// pocket's edge.
TEST(SumoWorld, TheSBendCorridorsFrameHasItsArcsCurvatureAndItsPocket) {
  auto world = open_world(load_scenario("sbend.yaml", 0.0), 1);
  ASSERT_TRUE(world);
  const auto& line = world->frame().lane0_centre;
  constexpr double kArcM = 150.0 * M_PI / 3.0, kAwayM = 25.0;
  const double left = 1.0 / (150.0 + 5.25), right = -1.0 / (150.0 - 5.25);
  const double start = line.project({150.0, -5.25}).s_m;  // where the first arc begins
  for (double s = start + kAwayM; s < start + kArcM - kAwayM; s += 1.0) {
    EXPECT_NEAR(line.curvature_1pm(s), left, 0.01 * left) << "s = " << s;
  }
  const double turnover = line.project({150.0 + 150.0 * std::sin(M_PI / 3.0) + 5.25 * std::sin(M_PI / 3.0),
                                        150.0 * (1.0 - std::cos(M_PI / 3.0)) - 5.25 * std::cos(M_PI / 3.0)})
                              .s_m;
  for (double s = turnover + kAwayM; s < turnover + kArcM * (144.75 / 150.0) - kAwayM; s += 1.0) {
    EXPECT_NEAR(line.curvature_1pm(s), right, 0.01 * std::fabs(right)) << "s = " << s;
  }
  int pocket_m = 0;
  for (const auto& st : world->route_stations(1.0)) {
    EXPECT_TRUE(st.lane_count == 2 || st.lane_count == 3) << st.s_m;
    pocket_m += st.lane_count == 3 ? 1 : 0;
  }
  EXPECT_NEAR(pocket_m, 200, 25) << "the third lane from the mid-block node to the second light";
  EXPECT_EQ(world->frame().lane_count, 3);
}

// The twin's fix in WGS84: by the S-bend network's UTM projection, as
// libsumo converts it, within a tenth of a metre on and off the route, and
// back; a network without a <location> projection gives no geodetic fix.
TEST(SumoWorld, AGeoReferencedNetworksFixIsItsProjectionsAndConvertsBack) {
  {
    auto plain = open_world(load_scenario("short.yaml", 0.0), 1);
    ASSERT_TRUE(plain);
    EXPECT_FALSE(plain->geodesy().has_value());
  }
  auto world = open_world(load_scenario("sbend.yaml", 0.0), 1);
  ASSERT_TRUE(world);
  ASSERT_TRUE(world->geodesy().has_value());
  const auto& line = world->frame().lane0_centre;
  for (double s = 0.0; s < line.length_m(); s += 23.0) {
    for (double d : {-3.0, 0.0, 5.25, 9.0}) {
      const auto xy = line.to_xy(s, d);
      const auto fix = world->geodesy()->to_geodetic(xy);
      const auto sumo = world->sumo().plane_to_lon_lat(xy);
      ASSERT_TRUE(sumo.ok());
      const auto off = vil::twin::local_east_north_m({sumo.value().y_m, sumo.value().x_m}, fix);
      EXPECT_LT(std::hypot(off.x_m, off.y_m), 0.1) << "s = " << s << ", d = " << d;
      const auto back = line.project(world->geodesy()->to_plane(fix));
      EXPECT_NEAR(back.s_m, s, 0.1);
      EXPECT_NEAR(back.d_m, d, 0.1);
    }
  }
  EXPECT_GT(world->geodesy()->to_geodetic(line.to_xy(0.0, 0.0)).lat_deg, 37.0);
}

// A scenario without a list of intersections: the twin finds the lights on
// the route itself, the same signal groups at the same stop lines as the
// list names, in route order, each named by its SUMO id.
TEST(SumoWorld, WithoutAListTheLightsOnTheRouteAreFoundWhereTheListPutsThem) {
  std::vector<std::pair<std::string, double>> listed, found;
  {
    auto world = open_world(load_scenario("short.yaml", 0.0), 1);
    ASSERT_TRUE(world);
    for (const auto& s : world->signals()) listed.emplace_back(s.intersection->tls_id, s.stop_line_s_m);
  }
  auto sc = load_scenario("short.yaml", 0.0);
  sc.intersections.clear();
  auto world = open_world(sc, 1);
  ASSERT_TRUE(world);
  for (const auto& s : world->signals()) {
    found.emplace_back(s.intersection->tls_id, s.stop_line_s_m);
    EXPECT_EQ(s.intersection->id, s.intersection->tls_id);
  }
  EXPECT_EQ(found, listed);
  EXPECT_EQ(listed.size(), 2u);
}
