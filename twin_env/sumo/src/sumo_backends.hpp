#pragma once

#include "vil/twin/sumo_bridge.hpp"

namespace vil::twin {

core::Result<std::unique_ptr<SumoBridge>> open_libsumo(const SumoLaunch& launch);
core::Result<std::unique_ptr<SumoBridge>> open_libtraci(const SumoLaunch& launch);

}  // namespace vil::twin
