#pragma once

// Which CPUs each of an experiment's concurrent runs is held to.

#include <sys/types.h>

#include <optional>
#include <vector>

namespace vil::front {

// The CPUs of run slot `slot` of `slots`: the allowed CPUs split into that
// many disjoint groups as even as they go (4 CPUs, 2 slots: {0,1} and {2,3});
// with more slots than CPUs, slot k shares CPU k mod n. The processes of one
// lockstep run hand each tick on to each other; on one CPU those hand-overs
// need no cross-CPU wake-up.
std::vector<int> cpus_of_slot(const std::vector<int>& allowed, int slots, int slot);

// The CPUs process or thread `pid` (0: the caller) may run on, its affinity mask; nullopt if unreadable.
std::optional<std::vector<int>> allowed_cpus(pid_t pid = 0);

// Moves the threads of process `root` and of the processes it started (and
// theirs) that are held to exactly the CPUs `from` onto `to`; a thread held
// elsewhere (by its own real-time settings) stays. Returns how many moved.
// The runs still going when no run waits for a slot get the free CPUs too.
int move_tree_affinity(pid_t root, const std::vector<int>& from, const std::vector<int>& to);

// The lowest slot of 0..slots-1 not in `taken`; nullopt when all are.
std::optional<int> free_slot(const std::vector<int>& taken, int slots);

}  // namespace vil::front
