#pragma once

// One line of JSON per decoded message, for operators checking a real
// unit's output (`vil spat decode`). Field names are J2735's.

#include <cstdint>
#include <string>
#include <vector>

#include "vil/j2735/j2735.hpp"

namespace vil::j2735 {

std::string to_json(const Spat& spat);
std::string to_json(const MapData& map);

// Decodes one packet (bare or 1609.2-wrapped MessageFrame) into its JSON
// line, or {"error": "..."} naming what was wrong.
std::string decode_to_json(const std::vector<std::uint8_t>& packet);

}  // namespace vil::j2735
