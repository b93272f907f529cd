#pragma once

// A JSON artifact on disk: written whole or not at all, read back into its
// type with the file and the field named in any error.

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "vil/core/result.hpp"

namespace vil::artifacts {

core::Status write_json_file(const std::string& path, const nlohmann::json& value);

template <class T>
core::Result<T> read_json_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) return core::make_error(std::string(what) + ": cannot open " + path);
  try {
    return nlohmann::json::parse(in).get<T>();
  } catch (const nlohmann::json::exception& e) {
    return core::make_error(std::string(what) + " " + path + ": " + e.what());
  }
}

}  // namespace vil::artifacts
