#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "vil/core/periodic_schedule.hpp"
#include "vil/lockstep/protocol.hpp"

namespace vil::lockstep {

// The newest sample of each (source, topic) published so far, kept sorted by
// (source, topic) so that a tick's manifest is the same bytes in every run.
// A process that holds every watermark holds every sample published before
// the tick, however many ticks it skipped.
void raise_watermark(Manifest& marks, const SampleRef& ref);

// Whether `process` works on `tick` (`TickMessage`: anything with tick(),
// final_tick() and working() getters, as the IDL's ClockTick): every process
// works on the start-up tick 0 and on the closing tick; between them, those
// the master lists as working.
template <class TickMessage, class Name>
bool works_on_tick(const TickMessage& tick, const Name& process) {
  if (tick.tick() == 0 || tick.final_tick()) return true;
  return std::find(tick.working().begin(), tick.working().end(), process) != tick.working().end();
}

// The first tick whose time (tick * step_ns) is at or after t_ns: the tick in
// which a task next due at t_ns runs.
inline std::uint64_t first_tick_at_or_after(std::int64_t t_ns, std::int64_t step_ns) {
  if (t_ns <= 0) return 0;
  return static_cast<std::uint64_t>(core::align_up_ns(t_ns, step_ns) / step_ns);
}

}  // namespace vil::lockstep
