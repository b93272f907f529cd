// libFuzzer target: one packet through the SPaT adapter's whole path
// (1609.2 unwrap, MessageFrame, SPaT or MAP decode, validation), and every
// SPaT or MAP it decodes encoded again: what the encoder writes must decode
// to the same message (a mismatch aborts, which libFuzzer reports).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "vil/j2735/ieee1609.hpp"
#include "vil/j2735/j2735.hpp"
#include "vil/j2735/json.hpp"
#include "vil/spat/spat_ingest.hpp"

namespace {

template <class Decode, class Encode>
void round_trip(const std::vector<std::uint8_t>& uper, Decode decode, Encode encode) {
  const auto message = decode(uper);
  if (!message) return;
  // The encoder checks constraints the decoder leaves to the adapter's validation.
  const auto again = encode(message.value());
  if (!again) return;
  const auto back = decode(again.value());
  if (!back || !(back.value() == message.value())) std::abort();
}

void re_encode(const std::uint8_t* data, std::size_t size) {
  const auto at = vil::j2735::locate_message_frame(data, size);
  if (!at) return;
  const auto frame = vil::j2735::decode_message_frame(data + at.value().offset, at.value().size);
  if (!frame) return;
  if (frame.value().message_id == vil::j2735::kSpatMessageId) {
    round_trip(frame.value().value, vil::j2735::decode_spat, vil::j2735::encode_spat);
  } else if (frame.value().message_id == vil::j2735::kMapDataMessageId) {
    round_trip(frame.value().value, vil::j2735::decode_map, vil::j2735::encode_map);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static vil::spat::SpatIngest ingest([] {
    vil::spat::IngestConfig c;
    c.intersections = {{1, "I1", {1, 2}}, {2, "I2", {1, 2}}, {3416, "vector", {1, 2}}};
    c.max_remaining_s = 300.0;
    c.max_clock_offset_s = 2.0;
    c.max_overdue_s = 0.5;
    return c;
  }());
  const vil::j2735::UtcTime now{1000, 30000};
  (void)ingest.ingest(data, size, now);
  (void)vil::j2735::decode_to_json(std::vector<std::uint8_t>(data, data + size))
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  re_encode(data, size);
  return 0;
}
