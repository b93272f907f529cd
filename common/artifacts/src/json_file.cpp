#include "vil/artifacts/json_file.hpp"

#include <cstdio>
#include <filesystem>

namespace vil::artifacts {

core::Status write_json_file(const std::string& path, const nlohmann::json& value) {
  // Written beside the target and renamed over it: a reader never sees half a file.
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << value.dump() << '\n';
    if (!out.flush()) return core::make_error("cannot write " + partial);
  }
  std::error_code renamed;
  std::filesystem::rename(partial, path, renamed);
  if (renamed) return core::make_error("cannot rename " + partial + " to " + path + ": " + renamed.message());
  return core::Ok{};
}

}  // namespace vil::artifacts
