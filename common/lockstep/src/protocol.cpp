#include "vil/lockstep/protocol.hpp"

#include <tuple>

#include "vil/lockstep/watermarks.hpp"

namespace vil::lockstep {

const SampleRef* first_missing(const Manifest& manifest, const std::string& self, const Holdings& holdings) {
  for (const auto& ref : manifest) {
    if (ref.source != self && !holdings.holds(ref)) return &ref;
  }
  return nullptr;
}

std::string describe(const SampleRef& ref) {
  return ref.topic + " #" + std::to_string(ref.sequence_number) + " from " + ref.source;
}

void raise_watermark(Manifest& marks, const SampleRef& ref) {
  const auto key = [](const SampleRef& r) { return std::tie(r.source, r.topic); };
  auto it = std::lower_bound(marks.begin(), marks.end(), ref,
                             [&](const SampleRef& a, const SampleRef& b) { return key(a) < key(b); });
  if (it != marks.end() && key(*it) == key(ref)) {
    it->sequence_number = std::max(it->sequence_number, ref.sequence_number);
    return;
  }
  marks.insert(it, ref);
}

}  // namespace vil::lockstep
