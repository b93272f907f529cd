#pragma once

// Runs PlannerCore::plan on a thread of its own in real-time mode, so that a
// 1 Hz Ipopt solve (tens to hundreds of milliseconds) never holds up the
// 20 Hz tracking MPC and the readers on the node's thread. One atomic state
// hands the work over: the node's thread owns request and result while the
// worker is idle or done; the worker owns them, and the core, while a request
// is pending. No lock, no allocation once the buffers have grown. The
// process's threads inherit runtime.realtime (or --sched-fifo); the worker
// leaves it for the default scheduling, so a solve never preempts the MPC
// or the DDS receive threads.
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "vil/node/realtime.hpp"
#include "vil/planner/planner_core.hpp"

namespace vil::planner_node {

struct PlanResult {
  planner::PlannerOutput out;
  std::int64_t inputs_ns = 0;  // when the inputs were taken: where the plan starts
  int lane = 0;                // the ego's lane then
};

class PlanWorker {
 public:
  explicit PlanWorker(planner::PlannerCore& core) : core_(core), thread_([this] { run(); }) {}
  ~PlanWorker() {
    stop_ = true;
    thread_.join();
  }
  PlanWorker(const PlanWorker&) = delete;
  PlanWorker& operator=(const PlanWorker&) = delete;

  bool idle() const { return state_ == kIdle; }
  // Node thread, when idle: starts a solve on a copy of the inputs.
  void request(const planner::PlannerInputs& inputs, std::int64_t now_ns) {
    request_ = inputs;
    result_.inputs_ns = now_ns;
    result_.lane = inputs.ego.lane_index;
    state_ = kRequested;
  }
  // Node thread: the finished solve, once (nullptr while none is ready).
  const PlanResult* take() {
    if (state_ != kDone) return nullptr;
    state_ = kIdle;
    return &result_;
  }

 private:
  enum State { kIdle, kRequested, kDone };
  void run() {
    pthread_setname_np(pthread_self(), "plan-worker");
    (void)node::leave_realtime_scheduling();
    while (!stop_) {
      if (state_ != kRequested) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      result_.out = core_.plan(request_);
      state_ = kDone;
    }
  }

  planner::PlannerCore& core_;
  planner::PlannerInputs request_;
  PlanResult result_;
  std::atomic<int> state_{kIdle};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace vil::planner_node
