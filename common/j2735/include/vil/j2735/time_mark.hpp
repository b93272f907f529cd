#pragma once

// J2735 time: TimeMark is tenths of a second within the current UTC hour
// (0..35999; 36000 marks a leap second; 36001 is "unknown"); MinuteOfTheYear
// and DSecond (milliseconds within the minute) stamp a message.

#include <cstdint>
#include <optional>

namespace vil::j2735 {

constexpr std::uint16_t kTimeMarkUnknown = 36001;
constexpr std::uint16_t kTimeMarkLeapSecond = 36000;
constexpr int kTenthsPerHour = 36000;

// UTC broken into the fields J2735 uses.
struct UtcTime {
  std::uint32_t minute_of_year = 0;  // 0..527039
  std::uint16_t dsecond_ms = 0;      // milliseconds within the minute
  // Tenths of a second within the hour (0..35999), rounded down.
  std::uint16_t time_mark() const;
};

UtcTime utc_from_unix_ns(std::int64_t unix_ns);

// The signed time from `now` to `mark` in seconds, taking the hour wrap into
// account: a mark up to half an hour ahead of `now` is in the future, one up
// to half an hour behind is in the past. nullopt for "unknown".
std::optional<double> seconds_until(std::uint16_t mark, const UtcTime& now);

// The TimeMark `seconds` after `now` (seconds >= 0), wrapped into the hour.
std::uint16_t time_mark_after(const UtcTime& now, double seconds);

}  // namespace vil::j2735
