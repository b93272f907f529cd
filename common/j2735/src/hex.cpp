#include "vil/j2735/hex.hpp"

#include <algorithm>

namespace vil::j2735 {
namespace {
int nibble(char c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  return -1;
}
}  // namespace

core::Result<std::vector<std::uint8_t>> parse_hex(std::string_view text) {
  if (text.size() % 2 != 0) {
    return core::make_error("hex: odd number of digits (" + std::to_string(text.size()) + ")");
  }
  std::vector<std::uint8_t> out(text.size() / 2);
  for (std::size_t i = 0; i < text.size(); i += 2) {
    const int hi = nibble(text[i]);
    const int lo = nibble(text[i + 1]);
    if (hi < 0 || lo < 0) {
      const std::size_t at = hi < 0 ? i : i + 1;
      return core::make_error("hex: '" + std::string(1, text[at]) + "' at position " + std::to_string(at) +
                              " is not a hex digit");
    }
    out[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return out;
}

core::Result<std::vector<std::uint8_t>> parse_hex_line(std::string_view line) {
  return parse_hex(line.substr(0, std::min(line.size(), line.find_first_of(" #\r\t"))));
}

std::string to_hex(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (auto b : bytes) {
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 15]);
  }
  return out;
}

}  // namespace vil::j2735
