#pragma once

#include <array>
#include <atomic>

namespace vil::core {

// Hands the newest value of T from one writer thread to one reader thread
// without locks or allocation (a triple buffer): the writer never waits, and
// the reader always gets a whole value, the newest one published before it
// read. T is copied; keep it small.
template <class T>
class LatestValue {
 public:
  explicit LatestValue(const T& initial = T{}) { buffers_.fill(initial); }

  // Writer thread only.
  void publish(const T& value) {
    buffers_[back_] = value;
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndexMask;
  }

  // Reader thread only: the newest published value, or the initial one before any.
  const T& read() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) != 0) {
      front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndexMask;
    }
    return buffers_[front_];
  }

 private:
  static constexpr int kIndexMask = 3;
  static constexpr int kFresh = 4;  // the middle buffer holds a value the reader has not taken
  std::array<T, 3> buffers_{};
  int back_ = 0;                // the writer's
  int front_ = 1;               // the reader's
  std::atomic<int> middle_{2};  // the one in between, and the fresh flag
};

}  // namespace vil::core
