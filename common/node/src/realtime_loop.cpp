#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "vil/node/node_runtime.hpp"

namespace vil::node {

void NodeRuntime::run_due_tasks(std::int64_t now_ns, const std::string* thread) {
  for (auto& task : tasks_) {
    if ((thread != nullptr && task.thread != *thread) || !task.schedule.is_due(now_ns)) {
      continue;
    }
    task.timing.on_iteration(task.schedule.next_due_ns(), now_ns);
    task.fn(now_ns);
    task.schedule.mark_run(now_ns);
  }
}

std::int64_t NodeRuntime::next_due_ns(std::int64_t now_ns, const std::string& thread) const {
  std::int64_t next = now_ns + kWaitSliceNs;
  for (const auto& task : tasks_) {
    if (task.thread == thread) next = std::min(next, task.schedule.next_due_ns());
  }
  return next;
}

void NodeRuntime::run_task_thread(const std::string& thread, std::int64_t start_ns, std::int64_t duration_ns) {
  (void)pthread_setname_np(pthread_self(), thread.substr(0, 15).c_str());  // the kernel's limit: 15 characters
  while (!stop_requested() && !task_threads_stop_) {
    const std::int64_t now = clock_->now_ns();
    if (duration_ns > 0 && now - start_ns >= duration_ns) {
      break;
    }
    run_due_tasks(now, &thread);
    const std::int64_t timeout = next_due_ns(now, thread) - clock_->now_ns();
    if (timeout > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(timeout));
  }
}

int NodeRuntime::run_realtime() {
  const std::int64_t start = core::align_up_ns(clock_->now_ns(), core::s_to_ns(options_.period_grid_s));
  for (auto& task : tasks_) {
    task.schedule = core::PeriodicSchedule(task.schedule.period_ns(), start + task.phase_ns);
  }
  set_health(msg::HEALTH_OK, "");
  const std::int64_t duration = core::s_to_ns(options_.duration_s);
  std::vector<std::thread> task_threads;
  std::vector<std::string> thread_names;
  for (const auto& task : tasks_) {
    if (!task.thread.empty() &&
        std::find(thread_names.begin(), thread_names.end(), task.thread) == thread_names.end()) {
      thread_names.push_back(task.thread);
    }
  }
  task_threads_stop_ = false;
  for (const auto& name : thread_names) {
    task_threads.emplace_back([this, &name, start, duration] { run_task_thread(name, start, duration); });
  }
  const std::string main_thread;
  while (!stop_requested()) {
    const std::int64_t now = clock_->now_ns();
    if (duration > 0 && now - start >= duration) {
      break;
    }
    run_due_tasks(now, &main_thread);
    const std::int64_t timeout = next_due_ns(now, main_thread) - clock_->now_ns();
    if (timeout > 0) {
      participant_->wait(timeout);
    }
    participant_->drain_readers();
  }
  task_threads_stop_ = true;
  for (auto& t : task_threads) t.join();
  return 0;
}

}  // namespace vil::node
