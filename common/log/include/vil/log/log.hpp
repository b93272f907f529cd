#pragma once

#include <spdlog/spdlog.h>

#include <string>

namespace vil::log {

// Sets up the process-wide logger: "[time] [process] [level] message" on stderr.
// Logging is for start-up, transitions and shutdown; never inside a hot loop.
void init(const std::string& process, const std::string& level = "info");

}  // namespace vil::log
