#include <gtest/gtest.h>

#include "vil/core/late_input_retry.hpp"

namespace {

using vil::core::LateInputRetry;

TEST(LateInputRetry, AFreshInputGoesAtTheStartAndTheRetryDoesNothing) {
  LateInputRetry r(true);
  EXPECT_TRUE(r.at_start(true));
  EXPECT_FALSE(r.at_retry());
  EXPECT_EQ(r.on_time(), 1U);
  EXPECT_EQ(r.retried(), 0U);
}

TEST(LateInputRetry, ALateInputGoesAtTheRetryOnce) {
  LateInputRetry r(true);
  EXPECT_FALSE(r.at_start(false));
  EXPECT_TRUE(r.at_retry());
  EXPECT_FALSE(r.at_retry()) << "one output per period";
  EXPECT_EQ(r.retried(), 1U);
}

TEST(LateInputRetry, EveryPeriodHasExactlyOneOutputWhateverTheInputs) {
  LateInputRetry r(true);
  int outputs = 0;
  for (int period = 0; period < 20; ++period) {
    const bool fresh = period % 3 != 0;
    outputs += r.at_start(fresh) ? 1 : 0;
    outputs += r.at_retry() ? 1 : 0;
  }
  EXPECT_EQ(outputs, 20);
  EXPECT_EQ(r.on_time() + r.retried(), 20U);
  EXPECT_EQ(r.retried(), 7U);
}

TEST(LateInputRetry, WithoutTheRetryTheOutputAlwaysGoesAtTheStart) {
  LateInputRetry r(false);
  EXPECT_TRUE(r.at_start(false));
  EXPECT_FALSE(r.at_retry());
  EXPECT_EQ(r.on_time(), 1U);
}

TEST(LateInputRetry, AStartHeldBackIsNotCarriedIntoTheNextPeriodWhenTheInputIsThenFresh) {
  LateInputRetry r(true);
  EXPECT_FALSE(r.at_start(false));
  EXPECT_TRUE(r.at_start(true)) << "a missed retry does not hold the next period";
  EXPECT_FALSE(r.at_retry());
}

}  // namespace
