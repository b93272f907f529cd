#include "vil/lockstep/follower.hpp"

#include <algorithm>

#include "vil/lockstep/watermarks.hpp"

namespace vil::lockstep {

std::uint64_t next_work_tick(const Tick& tick, const WorkPlan& plan) {
  const std::uint64_t next = tick.tick + 1;
  if (tick.tick == 0 || tick.step_ns <= 0 || plan.every_tick || !plan.next_due_ns) return next;
  return std::max(next, first_tick_at_or_after(*plan.next_due_ns, tick.step_ns));
}

void Follower::on_tick(const Tick& tick) {
  const bool already_done = acked_any_ && tick.tick <= ticks_completed_;
  if (!already_done && (!pending_ || tick.tick > pending_->tick)) pending_ = tick;
}

Follower::Step Follower::step(const Holdings& holdings) {
  Step s;
  if (!pending_) return s;
  const Tick& tick = *pending_;
  const bool handshake = tick.tick == 0;
  if (!handshake && !tick.final_tick && tick.tick < next_work_tick_) {
    ticks_completed_ = tick.tick;
    pending_.reset();
    s.action = Action::kSkip;
    return s;
  }
  if (handshake) {
    if (!holdings.matched(s.waiting_for)) return s;
  } else if (const SampleRef* missing = first_missing(tick.manifest, self_, holdings)) {
    s.waiting_for = describe(*missing);
    return s;
  }
  s.action = Action::kWork;
  return s;
}

Ack Follower::acknowledge(Manifest published, const WorkPlan& plan) {
  Ack ack;
  ack.tick = pending_->tick;
  ack.published = std::move(published);
  next_work_tick_ = next_work_tick(*pending_, plan);
  ack.next_tick = next_work_tick_;
  ticks_completed_ = pending_->tick;
  acked_any_ = true;
  pending_.reset();
  return ack;
}

}  // namespace vil::lockstep
