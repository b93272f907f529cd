#pragma once

#include <vector>

#include "localization.h"
#include "route.h"
#include "spat.h"
#include "vil/planner/planner_core.hpp"
#include "vil/planner/road_profile.hpp"
#include "world.h"

namespace vil::planner_node {

namespace vp = vil::planner;

// The planner's view of its input topics: what vil-planner plans on and
// what a snapshot exported from a recording holds. Field by field, so that
// the vectors keep their storage from one sample to the next.
void take_localization(const msg::Localization& m, vp::EgoObservation& ego);
void take_world(const msg::WorldVehicles& m, std::vector<vp::ObservedVehicle>& vehicles);
// An unavailable signal is UNKNOWN with no predicted colours; green_elapsed_s is left unset.
void take_spat(const msg::Spat& m, std::vector<vp::ObservedSignal>& signals);
// The route's curvature samples; refused (nothing taken) when they are not
// evenly spaced from s = 0 as the message says.
bool take_route(const msg::RouteMap& m, vp::RoadProfile& road);

}  // namespace vil::planner_node
