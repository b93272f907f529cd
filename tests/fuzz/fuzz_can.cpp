// libFuzzer target: hostile bytes on the vehicle bus. A UDP datagram goes
// through the cannelloni decoder; every frame it yields (or the input cut
// into one frame) through the decoder of every DBC message, whose result
// must be a value, never a crash.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "vil/can/cannelloni.hpp"
#include "vil_dbc.hpp"

namespace dbc = vil::can::dbc;

namespace {

void decode_all(const vil::can::CanFrame& f) {
  std::uint8_t counter = 0;
  dbc::ActCmd a;
  dbc::WheelSpeeds w;
  dbc::VehicleDynamics d;
  dbc::SteerDriver s;
  dbc::PowertrainEnergy e;
  (void)dbc::decode(f, a, counter);
  (void)dbc::decode(f, w, counter);
  (void)dbc::decode(f, d, counter);
  (void)dbc::decode(f, s, counter);
  (void)dbc::decode(f, e, counter);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string error;
  if (auto packet = vil::can::decode_cannelloni(data, size, &error)) {
    for (const auto& f : packet->frames) {
      decode_all(f);
    }
  }
  if (size >= 3) {  // id (2 bytes), dlc, data: the same bytes as one raw frame
    vil::can::CanFrame f;
    f.id = static_cast<std::uint32_t>(data[0] << 8 | data[1]);
    f.dlc = data[2];
    std::memcpy(f.data.data(), data + 3, std::min<std::size_t>(size - 3, 8));
    decode_all(f);
  }
  return 0;
}
