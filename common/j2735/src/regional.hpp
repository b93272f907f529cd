#pragma once

// Conversions shared by SPAT and MAP: regional extensions and intersection references.
#include <IntersectionReferenceID.h>
#include <RegionalExtensionList.h>

#include "asn_util.hpp"
#include "vil/j2735/j2735.hpp"

namespace vil::j2735::detail {

inline RegionalExtension_t* to_asn(const RegionalExtension& r) {
  auto* a = alloc<RegionalExtension_t>();
  a->regionId = r.region_id;
  set_octets(a->regExtValue, r.value.data(), r.value.size());
  return a;
}

inline RegionalExtensionList* regional_to_asn(const std::vector<RegionalExtension>& list) {
  if (list.empty()) {
    return nullptr;
  }
  auto* a = alloc<RegionalExtensionList>();
  for (const auto& r : list) {
    add(a->list, to_asn(r));
  }
  return a;
}

inline RegionalExtension from_asn(const RegionalExtension_t& a) {
  RegionalExtension r;
  r.region_id = static_cast<std::uint8_t>(a.regionId);
  r.value.assign(a.regExtValue.buf, a.regExtValue.buf + a.regExtValue.size);
  return r;
}

inline std::vector<RegionalExtension> regional_from_asn(const RegionalExtensionList* list) {
  std::vector<RegionalExtension> out;
  if (list != nullptr) {
    for (int i = 0; i < list->list.count; ++i) {
      out.push_back(from_asn(*list->list.array[i]));
    }
  }
  return out;
}

inline void reference_to_asn(const IntersectionReference& r, IntersectionReferenceID_t& a) {
  a.region = opt_value<RoadRegulatorID_t>(r.region);
  a.id = r.id;
}

inline IntersectionReference reference_from_asn(const IntersectionReferenceID_t& a) {
  return {from_opt<std::uint16_t>(a.region), static_cast<std::uint16_t>(a.id)};
}

}  // namespace vil::j2735::detail
