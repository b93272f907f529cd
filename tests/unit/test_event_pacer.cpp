#include <gtest/gtest.h>

#include "vil/core/event_pacer.hpp"

using vil::core::EventPacer;

namespace {
constexpr std::int64_t kMs = 1'000'000;
}

TEST(EventPacer, RunsOnEveryFifthEventOfA100HzSourceFor20Hz) {
  EventPacer pacer(45 * kMs, 75 * kMs);
  int runs = 0;
  for (int k = 0; k < 100; ++k) {
    runs += pacer.on_event(k * 10 * kMs + 300'000) ? 1 : 0;
  }
  EXPECT_EQ(runs, 20);
  EXPECT_EQ(pacer.event_runs(), 20u);
}

TEST(EventPacer, ClockStaysSilentWhileEventsCome) {
  EventPacer pacer(45 * kMs, 75 * kMs);
  for (int k = 0; k < 100; ++k) {
    (void)pacer.on_event(k * 10 * kMs);
    if (k % 5 == 2) {
      EXPECT_FALSE(pacer.on_clock(k * 10 * kMs)) << k;
    }
  }
  EXPECT_EQ(pacer.clock_runs(), 0u);
}

TEST(EventPacer, ClockTakesOverWhenEventsStop) {
  EventPacer pacer(45 * kMs, 75 * kMs);
  ASSERT_TRUE(pacer.on_event(0));
  EXPECT_FALSE(pacer.on_clock(50 * kMs));
  EXPECT_TRUE(pacer.on_clock(100 * kMs));
  EXPECT_FALSE(pacer.on_clock(150 * kMs));
  EXPECT_TRUE(pacer.on_clock(200 * kMs));
  EXPECT_EQ(pacer.clock_runs(), 2u);
  // An event 45 ms after the last clock run takes over again.
  EXPECT_FALSE(pacer.on_event(240 * kMs));
  EXPECT_TRUE(pacer.on_event(245 * kMs));
}

TEST(EventPacer, FirstCallRunsWhicheverItIs) {
  EventPacer a(45 * kMs, 75 * kMs), b(45 * kMs, 75 * kMs);
  EXPECT_TRUE(a.on_clock(0));
  EXPECT_TRUE(b.on_event(-5 * kMs));
}
