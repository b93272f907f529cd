#pragma once

// The roadside unit stand-in's core: the SPaT and MAP a fixed-time signal
// plan gives at a UTC time. Every link of a light is one J2735 signal group
// (link index + 1), as in the twin.

#include <cstdint>

#include "vil/j2735/j2735.hpp"
#include "vil/j2735/time_mark.hpp"
#include "vil/spat/signal_plan_file.hpp"

namespace vil::spat {

// Where the plan of `x` stands at `unix_s` (UTC seconds).
twin::ProgrammePosition plan_position(const PlannedIntersection& x, double unix_s);

// SPaT for `lights` at `unix_ns`: per signal group the current movement with
// its end time (minEndTime = maxEndTime = likelyTime: the plan is fixed) and
// the next two, each with its start time.
j2735::Spat rsu_spat(const std::vector<const PlannedIntersection*>& lights, std::int64_t unix_ns,
                     std::uint8_t revision);

// MAP for `lights`: one ingress lane per route lane (laneID = lane + 1)
// connected through its signal group to an egress lane (laneID = lane + 11).
j2735::MapData rsu_map(const std::vector<const PlannedIntersection*>& lights, std::uint8_t revision);

}  // namespace vil::spat
