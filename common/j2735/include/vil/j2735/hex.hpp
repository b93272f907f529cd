#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vil/core/result.hpp"

namespace vil::j2735 {

// Hex text (either case, no separators) to bytes; the error names the first bad character.
core::Result<std::vector<std::uint8_t>> parse_hex(std::string_view text);
std::string to_hex(const std::vector<std::uint8_t>& bytes);  // upper case
// One line of a capture file, "<hex> [# comment]": the bytes of the hex
// before the first blank or '#' (none for a blank line).
core::Result<std::vector<std::uint8_t>> parse_hex_line(std::string_view line);

}  // namespace vil::j2735
