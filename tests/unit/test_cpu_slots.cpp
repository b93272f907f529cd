// The CPUs `vil experiment` holds each of its concurrent runs to (cpu_per_run).
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cpu_slots.hpp"

namespace f = vil::front;

TEST(CpuSlots, TheAllowedCpusSplitIntoDisjointGroupsOnePerSlot) {
  const std::vector<int> allowed = {0, 1, 2, 3};
  EXPECT_EQ(f::cpus_of_slot(allowed, 2, 0), (std::vector<int>{0, 1}));
  EXPECT_EQ(f::cpus_of_slot(allowed, 2, 1), (std::vector<int>{2, 3}));
  EXPECT_EQ(f::cpus_of_slot({0, 1, 2}, 2, 0), (std::vector<int>{0}));
  EXPECT_EQ(f::cpus_of_slot({0, 1, 2}, 2, 1), (std::vector<int>{1, 2}));
  EXPECT_EQ(f::cpus_of_slot(allowed, 1, 0), allowed) << "one run at a time keeps every CPU";
}

TEST(CpuSlots, MoreSlotsThanCpusShareThemInTurn) {
  const std::vector<int> allowed = {4, 6};
  EXPECT_EQ(f::cpus_of_slot(allowed, 3, 0), (std::vector<int>{4}));
  EXPECT_EQ(f::cpus_of_slot(allowed, 3, 1), (std::vector<int>{6}));
  EXPECT_EQ(f::cpus_of_slot(allowed, 3, 2), (std::vector<int>{4}));
}

TEST(CpuSlots, NoCpusOrABadSlotLeavesTheRunUnpinned) {
  EXPECT_TRUE(f::cpus_of_slot({}, 2, 0).empty());
  EXPECT_TRUE(f::cpus_of_slot({0, 1}, 2, 2).empty());
  EXPECT_TRUE(f::cpus_of_slot({0, 1}, 0, 0).empty());
}

TEST(CpuSlots, ARunTakesTheLowestSlotNoRunningRunHolds) {
  EXPECT_EQ(f::free_slot({}, 2), 0);
  EXPECT_EQ(f::free_slot({0}, 2), 1);
  EXPECT_EQ(f::free_slot({1}, 2), 0);
  EXPECT_EQ(f::free_slot({0, 1}, 2), std::nullopt);
}

TEST(CpuSlots, ThisProcessMayRunOnAtLeastOneCpu) {
  const auto cpus = f::allowed_cpus();
  ASSERT_TRUE(cpus.has_value());
  EXPECT_FALSE(cpus->empty());
}

namespace {

std::vector<int> affinity_of(pid_t pid) {
  return f::allowed_cpus(pid).value_or(std::vector<int>{});
}

// A child held to `cpus` that starts a grandchild (which inherits them);
// both wait to be killed. Returns the child's pid and, through the pipe, the grandchild's.
pid_t start_held_pair(const std::vector<int>& cpus, pid_t& grandchild) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t child = fork();
  if (child == 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : cpus) CPU_SET(cpu, &set);
    (void)sched_setaffinity(0, sizeof set, &set);
    const pid_t g = fork();
    if (g == 0) {
      pause();
      _exit(0);
    }
    (void)!write(fds[1], &g, sizeof g);
    pause();
    _exit(0);
  }
  (void)!read(fds[0], &grandchild, sizeof grandchild);
  close(fds[0]);
  close(fds[1]);
  return child;
}

void stop_pair(pid_t child, pid_t grandchild) {
  kill(grandchild, SIGKILL);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
}

}  // namespace

TEST(CpuSlots, ARunsProcessTreeMovesFromItsSlotToTheGivenCpus) {
  const auto allowed = f::allowed_cpus().value_or(std::vector<int>{});
  ASSERT_FALSE(allowed.empty());
  const std::vector<int> slot = {allowed.front()};
  pid_t grandchild = -1;
  const pid_t child = start_held_pair(slot, grandchild);
  ASSERT_GT(child, 0);
  ASSERT_EQ(affinity_of(grandchild), slot);
  EXPECT_EQ(f::move_tree_affinity(child, slot, allowed), 2) << "the child's and the grandchild's thread";
  EXPECT_EQ(affinity_of(child), allowed);
  EXPECT_EQ(affinity_of(grandchild), allowed);
  stop_pair(child, grandchild);
}

TEST(CpuSlots, AThreadHeldToOtherCpusStaysWhereItIs) {
  const auto allowed = f::allowed_cpus().value_or(std::vector<int>{});
  ASSERT_GE(allowed.size(), 2u) << "this machine kind has 2 cores; the case needs two CPUs";
  const std::vector<int> elsewhere = {allowed.back()};
  pid_t grandchild = -1;
  const pid_t child = start_held_pair(elsewhere, grandchild);
  ASSERT_GT(child, 0);
  EXPECT_EQ(f::move_tree_affinity(child, {allowed.front()}, allowed), 0);
  EXPECT_EQ(affinity_of(child), elsewhere);
  EXPECT_EQ(affinity_of(grandchild), elsewhere);
  stop_pair(child, grandchild);
}
