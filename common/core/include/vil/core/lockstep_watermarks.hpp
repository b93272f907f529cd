#pragma once

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

#include "vil/core/periodic_schedule.hpp"

namespace vil::core {

// Lockstep bookkeeping that needs no middleware. `Ref` is any sample
// reference with topic(), source() and sequence_number() getters and a
// sequence_number(value) setter (the IDL's SampleRef).

// The newest sample of each (source, topic) published so far, kept sorted by
// (source, topic) so that a tick's manifest is the same bytes in every run.
// A process that holds every watermark holds every sample published before
// the tick, however many ticks it skipped.
template <class Ref>
void raise_watermark(std::vector<Ref>& marks, const Ref& ref) {
  const auto key = [](const Ref& r) { return std::tie(r.source(), r.topic()); };
  auto it =
      std::lower_bound(marks.begin(), marks.end(), ref, [&](const Ref& a, const Ref& b) { return key(a) < key(b); });
  if (it != marks.end() && key(*it) == key(ref)) {
    it->sequence_number(std::max(it->sequence_number(), ref.sequence_number()));
    return;
  }
  marks.insert(it, ref);
}

// Whether `process` works on `tick` (`Tick`: the IDL's ClockTick): every
// process works on the start-up tick 0 and on the closing tick; between them,
// those the master lists as working.
template <class Tick, class Name>
bool works_on_tick(const Tick& tick, const Name& process) {
  if (tick.tick() == 0 || tick.final_tick()) return true;
  return std::find(tick.working().begin(), tick.working().end(), process) != tick.working().end();
}

// The first tick whose time (tick * step_ns) is at or after t_ns: the tick in
// which a task next due at t_ns runs.
inline std::uint64_t first_tick_at_or_after(std::int64_t t_ns, std::int64_t step_ns) {
  if (t_ns <= 0) return 0;
  return static_cast<std::uint64_t>(align_up_ns(t_ns, step_ns) / step_ns);
}

}  // namespace vil::core
