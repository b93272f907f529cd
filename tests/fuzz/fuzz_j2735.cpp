// libFuzzer target: one packet through the SPaT adapter's whole path
// (1609.2 unwrap, MessageFrame, SPaT or MAP decode, validation), and every
// SPaT it accepts encoded again.
#include <cstddef>
#include <cstdint>

#include "vil/j2735/json.hpp"
#include "vil/spat/spat_ingest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static vil::spat::SpatIngest ingest([] {
    vil::spat::IngestConfig c;
    c.intersections = {{1, "I1", {1, 2}}, {2, "I2", {1, 2}}, {3416, "vector", {1, 2}}};
    return c;
  }());
  const vil::j2735::UtcTime now{1000, 30000};
  (void)ingest.ingest(data, size, now);
  (void)vil::j2735::decode_to_json(std::vector<std::uint8_t>(data, data + size));
  return 0;
}
