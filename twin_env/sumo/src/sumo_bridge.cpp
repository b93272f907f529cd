#include "sumo_backends.hpp"

namespace vil::twin {

core::Result<std::unique_ptr<SumoBridge>> open_sumo(const SumoLaunch& launch) {
  if (launch.backend == "libsumo") {
    return open_libsumo(launch);
  }
  if (launch.backend == "libtraci") {
    if (launch.binary.empty() && launch.port <= 0) {
      return core::make_error("sumo.port: libtraci without a binary connects to a running SUMO and needs its port");
    }
    return open_libtraci(launch);
  }
  return core::make_error("sumo.backend: '" + launch.backend + "' is not one of libsumo, libtraci");
}

}  // namespace vil::twin
