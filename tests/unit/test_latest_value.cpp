#include <gtest/gtest.h>

#include <thread>

#include "vil/core/latest_value.hpp"

using vil::core::LatestValue;

namespace {

// Three fields that must always be read together: a torn value breaks b == 2a, c == 3a.
struct Pose {
  long a = 0, b = 0, c = 0;
};

Pose pose(long a) {
  return {a, 2 * a, 3 * a};
}

}  // namespace

TEST(LatestValue, BeforeAnyPublishTheInitialValueIsRead) {
  LatestValue<Pose> v(pose(7));
  EXPECT_EQ(v.read().a, 7);
  EXPECT_EQ(v.read().c, 21);
}

TEST(LatestValue, TheNewestOfSeveralPublishesIsReadAndKeptUntilTheNext) {
  LatestValue<Pose> v;
  v.publish(pose(1));
  v.publish(pose(2));
  v.publish(pose(3));
  EXPECT_EQ(v.read().a, 3);
  EXPECT_EQ(v.read().a, 3);
  v.publish(pose(4));
  EXPECT_EQ(v.read().a, 4);
}

TEST(LatestValue, AReaderOnAnotherThreadNeverSeesATornOrOlderValue) {
  constexpr long kCount = 200'000;
  LatestValue<Pose> v;
  std::thread writer([&] {
    for (long a = 1; a <= kCount; ++a) v.publish(pose(a));
  });
  long last = 0, torn = 0, backwards = 0;
  while (last < kCount) {
    const Pose p = v.read();
    torn += (p.b != 2 * p.a || p.c != 3 * p.a) ? 1 : 0;
    backwards += p.a < last ? 1 : 0;
    last = p.a;
  }
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(backwards, 0);
  EXPECT_EQ(v.read().a, kCount);
}
