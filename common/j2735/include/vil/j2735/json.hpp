#pragma once

// One JSON object per decoded message, for operators checking a real
// unit's output (`vil spat decode`). Field names are J2735's.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "vil/j2735/j2735.hpp"

namespace vil::j2735 {

nlohmann::ordered_json to_json(const Spat& spat);
nlohmann::ordered_json to_json(const MapData& map);

// Decodes one packet (bare or 1609.2-wrapped MessageFrame) into its object,
// or {"error": "..."} naming what was wrong.
nlohmann::ordered_json decode_to_json(const std::vector<std::uint8_t>& packet);

}  // namespace vil::j2735
