// One SumoBridge implementation for both SUMO client libraries: libsumo and
// libtraci share their API and differ only in namespace. This file is
// compiled twice, once with VIL_SUMO_LIBTRACI defined.
#ifdef VIL_SUMO_LIBTRACI
#include <libsumo/libtraci.h>
#else
#include <libsumo/libsumo.h>
#endif

#include <atomic>
#include <exception>

#include "sumo_backends.hpp"

namespace vil::twin {

namespace {

namespace api = LIBSUMO_NAMESPACE;

#ifdef VIL_SUMO_LIBTRACI
constexpr const char* kBackend = "libtraci";
#else
constexpr const char* kBackend = "libsumo";
#endif

// SUMO's client libraries hold one simulation per process.
std::atomic<bool> g_open{false};

template <class F>
auto guarded(const std::string& what, F&& f) -> core::Result<decltype(f())> {
  try {
    return f();
  } catch (const std::exception& e) {
    return core::make_error(std::string(kBackend) + ": " + what + ": " + e.what());
  }
}

template <class F>
core::Status guarded_status(const std::string& what, F&& f) {
  return guarded(what, [&] {
    f();
    return core::Ok{};
  });
}

template <class T>
const T* result_as(const libsumo::TraCIResults& results, int var) {
  const auto it = results.find(var);
  return it == results.end() ? nullptr : dynamic_cast<const T*>(it->second.get());
}

double double_of(const libsumo::TraCIResults& r, int var) {
  const auto* d = result_as<libsumo::TraCIDouble>(r, var);
  return d != nullptr ? d->value : 0.0;
}

class Backend final : public SumoBridge {
 public:
  ~Backend() override { close(); }

  core::Status open(const SumoLaunch& launch) {
    if (g_open.exchange(true)) {
      return core::make_error(std::string(kBackend) + ": a SUMO simulation is already open in this process");
    }
    auto status = guarded_status("start", [&] { start(launch); });
    if (!status) {
      g_open.store(false);
      return status;
    }
    open_ = true;
    return core::Ok{};
  }

  core::Status step() override {
    return guarded_status("simulation step", [] { api::Simulation::step(); });
  }
  double time_s() override {
    auto t = guarded("time", [] { return api::Simulation::getTime(); });
    return t ? t.value() : 0.0;
  }
  double step_length_s() override {
    auto t = guarded("step length", [] { return api::Simulation::getDeltaT(); });
    return t ? t.value() : 0.0;
  }

  core::Status add_vehicle(const std::string& id, const std::string& route_id, const std::string& type_id,
                           int lane_index, double position_m, double speed_mps) override {
    return guarded_status("add vehicle '" + id + "'", [&] {
      api::Vehicle::add(id, route_id, type_id, "now", std::to_string(lane_index), std::to_string(position_m),
                        std::to_string(speed_mps));
    });
  }
  core::Status move_to_xy(const std::string& id, int lane_index, double x_m, double y_m, double angle_deg) override {
    // keepRoute 1: map onto the vehicle's own route (its edges and junction lanes).
    return guarded_status("move '" + id + "'",
                          [&] { api::Vehicle::moveToXY(id, "", lane_index, x_m, y_m, angle_deg, 1); });
  }
  core::Status move_on_lane(const std::string& id, const std::string& lane_id, double position_m,
                            double speed_mps) override {
    return guarded_status("move '" + id + "' on lane '" + lane_id + "'", [&] {
      api::Vehicle::moveTo(id, lane_id, position_m);
      api::Vehicle::setSpeed(id, speed_mps);
    });
  }
  core::Status release_speed(const std::string& id) override {
    return guarded_status("release the speed of '" + id + "'", [&] { api::Vehicle::setSpeed(id, -1.0); });
  }
  core::Status release_from_sumo(const std::string& id) override {
    return guarded_status("take control of '" + id + "'", [&] {
      api::Vehicle::setSpeedMode(id, 0);
      api::Vehicle::setLaneChangeMode(id, 0);
    });
  }
  core::Status remove_vehicle(const std::string& id) override {
    return guarded_status("remove '" + id + "'", [&] {
      if (subscribed_range_m_ > 0.0) {
        api::Vehicle::unsubscribeContext(id, libsumo::CMD_GET_VEHICLE_VARIABLE, subscribed_range_m_);
        subscribed_range_m_ = 0.0;
      }
      api::Vehicle::remove(id);
    });
  }
  core::Status subscribe_around(const std::string& id, double range_m) override {
    subscribed_range_m_ = range_m;
    return guarded_status("subscribe around '" + id + "'", [&] {
      api::Vehicle::subscribeContext(
          id, libsumo::CMD_GET_VEHICLE_VARIABLE, range_m,
          {libsumo::VAR_POSITION, libsumo::VAR_ANGLE, libsumo::VAR_SPEED, libsumo::VAR_ACCELERATION, libsumo::VAR_DECEL,
           libsumo::VAR_LENGTH, libsumo::VAR_WIDTH, libsumo::VAR_LANE_ID, libsumo::VAR_SIGNALS});
    });
  }
  core::Status vehicles_around(const std::string& id, std::vector<SumoVehicle>& out) override {
    return guarded_status("vehicles around '" + id + "'", [&] {
      out.clear();
      for (const auto& [vid, r] : api::Vehicle::getContextSubscriptionResults(id)) {
        if (vid == id) {
          continue;
        }
        SumoVehicle v;
        v.id = vid;
        if (const auto* p = result_as<libsumo::TraCIPosition>(r, libsumo::VAR_POSITION)) {
          v.x_m = p->x;
          v.y_m = p->y;
        }
        if (const auto* lane = result_as<libsumo::TraCIString>(r, libsumo::VAR_LANE_ID)) {
          v.lane_id = lane->value;
        }
        v.angle_deg = double_of(r, libsumo::VAR_ANGLE);
        v.speed_mps = double_of(r, libsumo::VAR_SPEED);
        v.accel_mps2 = double_of(r, libsumo::VAR_ACCELERATION);
        v.decel_mps2 = double_of(r, libsumo::VAR_DECEL);
        v.length_m = double_of(r, libsumo::VAR_LENGTH);
        v.width_m = double_of(r, libsumo::VAR_WIDTH);
        if (const auto* signals = result_as<libsumo::TraCIInt>(r, libsumo::VAR_SIGNALS)) {
          v.signals = signals->value;
        }
        out.push_back(std::move(v));
      }
    });
  }

  core::Status lane_occupants(const std::string& lane_id, std::vector<LaneOccupant>& out) override {
    return guarded_status("vehicles on lane '" + lane_id + "'", [&] {
      out.clear();
      for (const auto& vid : api::Lane::getLastStepVehicleIDs(lane_id)) {
        out.push_back(
            {vid, api::Vehicle::getLanePosition(vid), api::Vehicle::getSpeed(vid), api::Vehicle::getLength(vid)});
      }
    });
  }

  core::Result<std::vector<double>> lane_shape_xy(const std::string& lane_id) override {
    return guarded("shape of lane '" + lane_id + "'", [&] {
      std::vector<double> xy;
      for (const auto& p : api::Lane::getShape(lane_id).value) {
        xy.push_back(p.x);
        xy.push_back(p.y);
      }
      return xy;
    });
  }
  core::Result<std::vector<std::string>> route_edges(const std::string& route_id) override {
    return guarded("edges of route '" + route_id + "'", [&] { return api::Route::getEdges(route_id); });
  }
  core::Status add_route(const std::string& route_id, const std::vector<std::string>& edges) override {
    return guarded_status("add route '" + route_id + "'", [&] { api::Route::add(route_id, edges); });
  }
  core::Result<std::vector<std::string>> find_route(const std::string& from_edge, const std::string& to_edge) override {
    return guarded("route from '" + from_edge + "' to '" + to_edge + "'",
                   [&] { return api::Simulation::findRoute(from_edge, to_edge).edges; });
  }
  core::Result<int> lane_count(const std::string& edge_id) override {
    return guarded("lanes of edge '" + edge_id + "'", [&] { return api::Edge::getLaneNumber(edge_id); });
  }

  core::Result<double> lane_width_m(const std::string& lane_id) override {
    return guarded("width of lane '" + lane_id + "'", [&] { return api::Lane::getWidth(lane_id); });
  }
  core::Result<Point2> plane_to_lon_lat(Point2 xy) override {
    return guarded("geodetic place of a point", [&] {
      const auto p = api::Simulation::convertGeo(xy.x_m, xy.y_m);
      return Point2{p.x, p.y};
    });
  }
  core::Result<double> lane_length_m(const std::string& lane_id) override {
    return guarded("length of lane '" + lane_id + "'", [&] { return api::Lane::getLength(lane_id); });
  }
  core::Result<std::vector<SumoLaneLink>> lane_links(const std::string& lane_id) override {
    return guarded("links of lane '" + lane_id + "'", [&] {
      std::vector<SumoLaneLink> links;
      for (const auto& c : api::Lane::getLinks(lane_id)) links.push_back({c.approachedLane, c.approachedInternal});
      return links;
    });
  }

  core::Result<std::vector<std::string>> traffic_lights() override {
    return guarded("traffic lights", [] { return api::TrafficLight::getIDList(); });
  }
  core::Result<std::vector<ProgrammePhase>> programme(const std::string& tls_id) override {
    return guarded("programme of '" + tls_id + "'", [&] {
      const std::string current = api::TrafficLight::getProgram(tls_id);
      std::vector<ProgrammePhase> phases;
      for (const auto& logic : api::TrafficLight::getAllProgramLogics(tls_id)) {
        if (logic.programID != current) {
          continue;
        }
        for (const auto& phase : logic.phases) {
          phases.push_back({phase->duration, phase->state});
        }
      }
      return phases;
    });
  }
  core::Result<std::vector<SumoLink>> controlled_links(const std::string& tls_id) override {
    return guarded("links of '" + tls_id + "'", [&] {
      std::vector<SumoLink> links;
      for (const auto& per_index : api::TrafficLight::getControlledLinks(tls_id)) {
        // A link index may control several connections; the first describes it.
        links.push_back(per_index.empty() ? SumoLink{}
                                          : SumoLink{per_index.front().fromLane, per_index.front().toLane});
      }
      return links;
    });
  }
  core::Result<int> phase_index(const std::string& tls_id) override {
    return guarded("phase of '" + tls_id + "'", [&] { return api::TrafficLight::getPhase(tls_id); });
  }
  core::Result<double> next_switch_s(const std::string& tls_id) override {
    return guarded("next switch of '" + tls_id + "'", [&] { return api::TrafficLight::getNextSwitch(tls_id); });
  }
  core::Status set_programme_position(const std::string& tls_id, int phase_index, double time_left_s) override {
    return guarded_status("set phase of '" + tls_id + "'", [&] {
      api::TrafficLight::setPhase(tls_id, phase_index);
      api::TrafficLight::setPhaseDuration(tls_id, time_left_s);
    });
  }
  core::Result<std::string> link_states(const std::string& tls_id) override {
    return guarded("state of '" + tls_id + "'", [&] { return api::TrafficLight::getRedYellowGreenState(tls_id); });
  }

  core::Result<std::vector<SumoCollision>> collisions() override {
    return guarded("collisions", [] {
      std::vector<SumoCollision> out;
      for (const auto& c : api::Simulation::getCollisions()) {
        out.push_back({c.collider, c.victim, c.type, c.lane, c.colliderSpeed, c.victimSpeed, c.pos});
      }
      return out;
    });
  }

  void close() override {
    if (!open_) {
      return;
    }
    open_ = false;
    (void)guarded_status("close", [] { api::Simulation::close(); });
    g_open.store(false);
  }

 private:
  static void start(const SumoLaunch& launch) {
#ifdef VIL_SUMO_LIBTRACI
    if (launch.binary.empty()) {
      api::Simulation::init(launch.port, libsumo::DEFAULT_NUM_RETRIES, launch.host);
      return;
    }
    std::vector<std::string> cmd{launch.binary};
    cmd.insert(cmd.end(), launch.args.begin(), launch.args.end());
    api::Simulation::start(cmd, launch.port > 0 ? launch.port : -1);
#else
    api::Simulation::load(launch.args);
#endif
  }

  bool open_ = false;
  double subscribed_range_m_ = 0.0;  // one context subscription: the ego's
};

}  // namespace

#ifdef VIL_SUMO_LIBTRACI
core::Result<std::unique_ptr<SumoBridge>> open_libtraci(const SumoLaunch& launch) {
#else
core::Result<std::unique_ptr<SumoBridge>> open_libsumo(const SumoLaunch& launch) {
#endif
  auto backend = std::make_unique<Backend>();
  if (auto status = backend->open(launch); !status) {
    return status.error();
  }
  return std::unique_ptr<SumoBridge>(std::move(backend));
}

}  // namespace vil::twin
