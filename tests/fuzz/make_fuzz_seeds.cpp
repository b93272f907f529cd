// Writes a fuzz target's seed corpus. j2735: the roadside unit's SPaT and
// MAP, bare and 1609.2-wrapped, a SPaT with optional fields, and every
// interoperability vector; can: a cannelloni packet of every DBC frame;
// config: the shipped configuration and scenario files.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "vil/can/cannelloni.hpp"
#include "vil/j2735/hex.hpp"
#include "vil/j2735/j2735.hpp"
#include "vil/spat/rsu.hpp"
#include "vil_dbc.hpp"

namespace {

bool write(const std::string& dir, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

std::vector<std::uint8_t> wrapped(const std::vector<std::uint8_t>& frame) {
  std::vector<std::uint8_t> out = {0x03, 0x81, 0x00, 0x40, 0x03, 0x80};
  out.push_back(static_cast<std::uint8_t>(frame.size() < 128 ? frame.size() : 0x7f));
  out.insert(out.end(), frame.begin(), frame.end());
  return out;
}

// Every hex line of the interoperability vectors' files, one seed each.
bool write_vectors(const std::string& dir, const std::filesystem::path& vectors) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(vectors)) {
    const auto name = entry.path().filename().string();
    if (name.find("_uper.txt") == std::string::npos && name.find("_wrapped.txt") == std::string::npos) {
      continue;
    }
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      auto bytes = vil::j2735::parse_hex_line(line);
      if (bytes && !bytes.value().empty() && !write(dir, "vector_" + std::to_string(++n), bytes.value())) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

int j2735_seeds(const std::string& dir, const char* vectors) {
  vil::spat::PlannedIntersection x;
  x.tls_id = "J1";
  x.j2735_id = 1;
  x.through_links = {0, 2};
  x.phases = {{27, "GGGrrrr"}, {3, "yyyrrrr"},  {2, "rrrrrrr"}, {6, "rrrGrrr"}, {3, "rrryrrr"},
              {2, "rrrrrrr"},  {32, "rrrrGGG"}, {3, "rrrryyy"}, {2, "rrrrrrr"}};
  auto spat = vil::spat::rsu_spat({&x}, 1'797'292'830'000'000'000LL, 1);
  auto& first = spat.intersections[0].states[0];
  first.movement_name = "main through";
  first.maneuver_assist_list = {{1, 20, 100, true, false, {{1, {0x00}}}}};
  first.state_time_speed[0].speeds = {{2, 139, 3, 300, 1, {}}};
  spat.intersections[0].regional = {{2, {0x12, 0x34}}};
  const auto spat_frame = vil::j2735::encode_spat_frame(spat);
  const auto map_frame = vil::j2735::encode_map_frame(vil::spat::rsu_map({&x}, 1));
  if (!spat_frame || !map_frame) {
    std::cerr << "make_fuzz_seeds: encoding failed\n";
    return 1;
  }
  const bool ok = write(dir, "spat", spat_frame.value()) && write(dir, "map", map_frame.value()) &&
                  write(dir, "spat_1609", wrapped(spat_frame.value()));
  const bool vectors_ok = vectors == nullptr || !std::filesystem::is_directory(vectors) || write_vectors(dir, vectors);
  return ok && vectors_ok ? 0 : 1;
}

int can_seeds(const std::string& dir) {
  namespace dbc = vil::can::dbc;
  std::vector<vil::can::CanFrame> frames(5);
  dbc::PowertrainEnergy energy;
  energy.battery_voltage_v = 350.0;
  const bool encoded = dbc::encode(dbc::ActCmd{100.0, 0.1, true}, 1, frames[0]).ok() &&
                       dbc::encode(dbc::WheelSpeeds{10, 10, 10, 10}, 2, frames[1]).ok() &&
                       dbc::encode(dbc::VehicleDynamics{10, 0.1, 0.5}, 3, frames[2]).ok() &&
                       dbc::encode(dbc::SteerDriver{0.1, 0.5, false, false, 0.0}, 4, frames[3]).ok() &&
                       dbc::encode(energy, 5, frames[4]).ok();
  std::vector<std::uint8_t> packet;
  vil::can::encode_cannelloni(frames.data(), frames.size(), 7, packet);
  std::vector<std::uint8_t> raw = {0x02, 0x01, 8};  // one frame as id, dlc, data
  raw.insert(raw.end(), frames[2].data.begin(), frames[2].data.end());
  return encoded && write(dir, "cannelloni", packet) && write(dir, "raw_frame", raw) ? 0 : 1;
}

int config_seeds(const std::string& dir) {
  int n = 0;
  for (const char* rel :
       {"scenarios/default.yaml", "scenarios/short_actual.yaml", "scenarios/corridor_1km/signal_plan.yaml",
        "config/planner.yaml", "config/twin.yaml", "config/spat_ingest.yaml"}) {
    std::ifstream in(std::string(VIL_DEPLOY_DIR) + "/" + rel, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.empty() || !write(dir, "config_" + std::to_string(++n), {text.begin(), text.end()})) {
      return 1;
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::cerr << "usage: make_fuzz_seeds j2735|can|config DIR [VECTORS_DIR]\n";
    return 2;
  }
  const std::string kind = argv[1];
  if (kind == "j2735") {
    return j2735_seeds(argv[2], argc == 4 ? argv[3] : nullptr);
  }
  if (kind == "can") {
    return can_seeds(argv[2]);
  }
  if (kind == "config") {
    return config_seeds(argv[2]);
  }
  std::cerr << "make_fuzz_seeds: unknown corpus '" << kind << "'\n";
  return 2;
}
