#pragma once

// Which DDS domain a run of this host may take: a run on a domain another
// run holds would read that run's ticks and commands and publish its own
// into it.

#include <functional>
#include <optional>
#include <vector>

namespace vil::front {

constexpr int kLastDdsDomain = 232;  // Fast DDS's highest domain id with the default port mapping

// The UDP ports a run on `domain` binds on this host: Fast DDS's first
// participant's metatraffic unicast port (7400 + 250 d + 10) and the
// CAN-over-UDP pair of can_bus: auto (29000 + 2 d and the next).
std::vector<int> ports_of_domain(int domain);

// True when one of ports_of_domain(domain) cannot be bound: some process
// on this host holds the domain.
bool domain_in_use_on_host(int domain);

// The first domain of [first, first + count), searched from first + start
// on and wrapping, that is not in `taken` and not `in_use`.
std::optional<int> pick_free_domain(int first, int count, int start, const std::vector<int>& taken,
                                    const std::function<bool(int)>& in_use);

}  // namespace vil::front
