// libFuzzer target: hostile configuration text through the YAML reader and
// the scenario and signal-plan loaders: every problem must come back as an
// error naming the key, never a crash or an exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "vil/config/config_reader.hpp"
#include "vil/spat/signal_plan_file.hpp"
#include "vil/twin/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  {
    auto reader = vil::config::ConfigReader::from_string(text, "fuzz");
    (void)vil::twin::read_scenario(reader);
    (void)reader.finish();
  }
  {
    auto reader = vil::config::ConfigReader::from_string(text, "fuzz");
    const auto plan = vil::spat::read_signal_plan(reader);
    if (reader.finish()) {
      (void)vil::spat::check_signal_plan(plan);
    }
  }
  {
    auto reader = vil::config::ConfigReader::from_string(text, "fuzz");
    auto section = reader.section("planner");
    (void)section.number("planner_rate_hz", 0.1, 20.0);
    (void)section.text_list("lanes");
    (void)section.section_list("items");
    (void)reader.finish();
  }
  return 0;
}
