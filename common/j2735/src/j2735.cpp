// MessageFrame: message id plus the open-type value (an OCTET STRING on the wire, see the ASN.1 module).
#include "vil/j2735/j2735.hpp"

#include <MessageFrame.h>

#include "asn_util.hpp"

namespace vil::j2735 {

const char* to_string(MovementPhase phase) {
  switch (phase) {
    case MovementPhase::kUnavailable: return "unavailable";
    case MovementPhase::kDark: return "dark";
    case MovementPhase::kStopThenProceed: return "stop-Then-Proceed";
    case MovementPhase::kStopAndRemain: return "stop-And-Remain";
    case MovementPhase::kPreMovement: return "pre-Movement";
    case MovementPhase::kPermissiveMovementAllowed: return "permissive-Movement-Allowed";
    case MovementPhase::kProtectedMovementAllowed: return "protected-Movement-Allowed";
    case MovementPhase::kPermissiveClearance: return "permissive-clearance";
    case MovementPhase::kProtectedClearance: return "protected-clearance";
    case MovementPhase::kCautionConflictingTraffic: return "caution-Conflicting-Traffic";
  }
  return "invalid";
}

core::Result<MessageFrame> decode_message_frame(const std::uint8_t* data, std::size_t size) {
  detail::AsnOwned<MessageFrame_t> a(asn_DEF_MessageFrame);
  try {
    if (auto ok = detail::decode_uper(asn_DEF_MessageFrame, a, data, size, detail::Check::kConstraints); !ok) {
      return ok.error();
    }
    MessageFrame frame;
    frame.message_id = static_cast<int>(a->messageId);
    frame.value.assign(a->value.buf, a->value.buf + a->value.size);
    return frame;
  } catch (const std::bad_alloc&) {
    return core::make_error("MessageFrame: out of memory while decoding");
  }
}

core::Result<std::vector<std::uint8_t>> encode_message_frame(const MessageFrame& frame) {
  detail::AsnOwned<MessageFrame_t> a(asn_DEF_MessageFrame);
  try {
    *a.out() = detail::alloc<MessageFrame_t>();
    a->messageId = frame.message_id;
    detail::set_octets(a->value, frame.value.data(), frame.value.size());
    return detail::encode_uper(asn_DEF_MessageFrame, a.get());
  } catch (const std::bad_alloc&) {
    return core::make_error("MessageFrame: out of memory while encoding");
  }
}

namespace {
core::Result<std::vector<std::uint8_t>> frame_of(int message_id, core::Result<std::vector<std::uint8_t>> value) {
  if (!value) {
    return value.error();
  }
  return encode_message_frame({message_id, std::move(value.value())});
}
}  // namespace

core::Result<std::vector<std::uint8_t>> encode_spat_frame(const Spat& spat) {
  return frame_of(kSpatMessageId, encode_spat(spat));
}

core::Result<std::vector<std::uint8_t>> encode_map_frame(const MapData& map) {
  return frame_of(kMapDataMessageId, encode_map(map));
}

}  // namespace vil::j2735
