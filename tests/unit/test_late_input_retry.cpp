#include <gtest/gtest.h>

#include "vil/core/late_input_retry.hpp"

namespace {

using vil::core::LateInputRetry;

TEST(LateInputRetry, AFreshInputGoesAtTheStartAndNoRetrySendsAgain) {
  LateInputRetry r(true);
  EXPECT_TRUE(r.at_start(true));
  EXPECT_FALSE(r.at_retry(true, false));
  EXPECT_FALSE(r.at_retry(true, true));
  EXPECT_EQ(r.on_time(), 1U);
  EXPECT_EQ(r.retried(), 0U);
}

TEST(LateInputRetry, ALateInputGoesAtTheFirstRetryThatFindsIt) {
  LateInputRetry r(true);
  EXPECT_FALSE(r.at_start(false));
  EXPECT_FALSE(r.at_retry(false, false)) << "not in yet, and more retries to come";
  EXPECT_TRUE(r.at_retry(true, false));
  EXPECT_FALSE(r.at_retry(true, true)) << "one output per period";
  EXPECT_EQ(r.retried(), 1U);
  EXPECT_EQ(r.stale(), 0U);
}

TEST(LateInputRetry, TheLastRetrySendsWithoutTheInput) {
  LateInputRetry r(true);
  EXPECT_FALSE(r.at_start(false));
  EXPECT_FALSE(r.at_retry(false, false));
  EXPECT_TRUE(r.at_retry(false, true));
  EXPECT_EQ(r.retried(), 0U);
  EXPECT_EQ(r.stale(), 1U);
}

TEST(LateInputRetry, EveryPeriodHasExactlyOneOutputWhateverTheInputs) {
  LateInputRetry r(true);
  int outputs = 0;
  for (int period = 0; period < 30; ++period) {
    const bool at_start = period % 3 != 0;
    const bool at_first_retry = period % 5 == 0;
    outputs += r.at_start(at_start) ? 1 : 0;
    outputs += r.at_retry(at_first_retry, false) ? 1 : 0;
    outputs += r.at_retry(false, true) ? 1 : 0;
  }
  EXPECT_EQ(outputs, 30);
  EXPECT_EQ(r.on_time() + r.retried() + r.stale(), 30U);
  EXPECT_EQ(r.retried(), 2U);  // periods 0 and 15
  EXPECT_EQ(r.stale(), 8U);
}

TEST(LateInputRetry, WithoutRetriesTheOutputAlwaysGoesAtTheStart) {
  LateInputRetry r(false);
  EXPECT_TRUE(r.at_start(false));
  EXPECT_FALSE(r.at_retry(true, true));
  EXPECT_EQ(r.on_time(), 1U);
}

TEST(LateInputRetry, AStartHeldBackIsNotCarriedIntoTheNextPeriod) {
  LateInputRetry r(true);
  EXPECT_FALSE(r.at_start(false));
  EXPECT_TRUE(r.at_start(true)) << "a period whose retries did not run does not hold the next one";
  EXPECT_FALSE(r.at_retry(true, true));
}

TEST(LateInputRetry, AdvisesAPhaseShiftOnceAfterAWindowWithTooManyLateInputs) {
  LateInputRetry r(true, 10, 3);
  for (int period = 0; period < 10; ++period) {
    r.at_start(period >= 3);  // three late inputs in the window
    EXPECT_EQ(r.phase_shift_advised(), period == 9) << period;
    r.at_retry(false, true);
  }
  EXPECT_FALSE(r.phase_shift_advised()) << "said once";
  for (int period = 0; period < 10; ++period) {
    r.at_start(period >= 2);  // two: below the threshold
    EXPECT_FALSE(r.phase_shift_advised()) << period;
    r.at_retry(true, false);
  }
}

TEST(LateInputRetry, AdvisesNoShiftWithoutRetries) {
  LateInputRetry r(false, 10, 3);
  for (int period = 0; period < 10; ++period) r.at_start(false);
  EXPECT_FALSE(r.phase_shift_advised());
}

}  // namespace
