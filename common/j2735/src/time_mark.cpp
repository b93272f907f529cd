#include "vil/j2735/time_mark.hpp"

#include <cmath>
#include <ctime>

namespace vil::j2735 {

std::uint16_t UtcTime::time_mark() const {
  const std::uint32_t tenths = (minute_of_year % 60U) * 600U + dsecond_ms / 100U;
  return static_cast<std::uint16_t>(tenths % kTenthsPerHour);
}

UtcTime utc_from_unix_ns(std::int64_t unix_ns) {
  const std::int64_t ms = unix_ns / 1'000'000;
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm parts{};
  gmtime_r(&seconds, &parts);
  UtcTime t;
  t.minute_of_year = static_cast<std::uint32_t>(parts.tm_yday * 1440 + parts.tm_hour * 60 + parts.tm_min);
  t.dsecond_ms = static_cast<std::uint16_t>(parts.tm_sec * 1000 + ms % 1000);
  return t;
}

std::optional<double> seconds_until(std::uint16_t mark, const UtcTime& now) {
  if (mark > kTimeMarkLeapSecond) {
    return std::nullopt;
  }
  const double now_tenths = (now.minute_of_year % 60U) * 600.0 + now.dsecond_ms / 100.0;
  double d = mark - now_tenths;
  if (d < -kTenthsPerHour / 2.0) {
    d += kTenthsPerHour;
  } else if (d > kTenthsPerHour / 2.0) {
    d -= kTenthsPerHour;
  }
  return d / 10.0;
}

std::uint16_t time_mark_after(const UtcTime& now, double seconds) {
  const double now_tenths = (now.minute_of_year % 60U) * 600.0 + now.dsecond_ms / 100.0;
  const auto tenths = static_cast<long>(std::floor(now_tenths + seconds * 10.0 + 1e-6));
  return static_cast<std::uint16_t>(tenths % kTenthsPerHour);
}

}  // namespace vil::j2735
