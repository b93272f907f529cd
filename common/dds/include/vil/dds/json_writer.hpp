#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vil::dds {

// Minimal streaming JSON writer for printing samples (vil dump) and reports.
// Non-finite numbers are written as null, since JSON has no NaN.
class JsonWriter {
 public:
  void begin_object();
  void end_object();
  void begin_array();
  void end_array();
  void key(std::string_view k);
  void number(double v);
  void integer(std::int64_t v);
  void integer(std::uint64_t v);
  void integer(std::int32_t v) { integer(static_cast<std::int64_t>(v)); }
  void integer(std::uint32_t v) { integer(static_cast<std::uint64_t>(v)); }
  void integer(std::int16_t v) { integer(static_cast<std::int64_t>(v)); }
  void integer(std::uint16_t v) { integer(static_cast<std::uint64_t>(v)); }
  void integer(std::uint8_t v) { integer(static_cast<std::uint64_t>(v)); }
  void boolean(bool v);
  void string(std::string_view v);

  const std::string& str() const { return out_; }
  void clear();

 private:
  void separate();
  void write_quoted(std::string_view v);
  std::string out_;
  std::vector<bool> first_in_scope_;
  bool after_key_ = false;
};

}  // namespace vil::dds
