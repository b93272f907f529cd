#pragma once

// Helpers between the asn1c C structures and the C++ model. asn1c frees a
// structure with free(), so everything handed to it is allocated with calloc.

#include <BIT_STRING.h>
#include <OCTET_STRING.h>
#include <asn_application.h>

#include <cstdlib>
#include <cstring>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "vil/core/result.hpp"

namespace vil::j2735::detail {

// Owns a structure asn1c allocated (decode) or that is built for it (encode).
template <class T>
class AsnOwned {
 public:
  explicit AsnOwned(asn_TYPE_descriptor_t& td) : td_(td) {}
  ~AsnOwned() {
    if (ptr_ != nullptr) {
      td_.free_struct(&td_, ptr_, 0);
    }
  }
  AsnOwned(const AsnOwned&) = delete;
  AsnOwned& operator=(const AsnOwned&) = delete;
  T* get() const { return ptr_; }
  T** out() { return &ptr_; }
  T* operator->() const { return ptr_; }

 private:
  asn_TYPE_descriptor_t& td_;
  T* ptr_ = nullptr;
};

template <class T>
T* alloc() {
  void* p = std::calloc(1, sizeof(T));
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return static_cast<T*>(p);
}

template <class T, class V>
T* opt_value(const std::optional<V>& v) {
  if (!v) {
    return nullptr;
  }
  T* p = alloc<T>();
  *p = static_cast<T>(*v);
  return p;
}

template <class V, class T>
std::optional<V> from_opt(const T* p) {
  if (p == nullptr) {
    return std::nullopt;
  }
  return static_cast<V>(*p);
}

inline void set_octets(OCTET_STRING_t& os, const void* data, std::size_t size) {
  if (OCTET_STRING_fromBuf(&os, static_cast<const char*>(data), static_cast<int>(size)) != 0) {
    throw std::bad_alloc();
  }
}

inline OCTET_STRING_t* opt_string(const std::optional<std::string>& s) {
  if (!s) {
    return nullptr;
  }
  auto* os = alloc<OCTET_STRING_t>();
  set_octets(*os, s->data(), s->size());
  return os;
}

inline std::optional<std::string> from_string(const OCTET_STRING_t* os) {
  if (os == nullptr) {
    return std::nullopt;
  }
  return std::string(reinterpret_cast<const char*>(os->buf), os->size);
}

// A BIT STRING of `bits` bits (at most 16) from/to an integer whose most
// significant of those bits is named bit 0.
inline void set_bits(BIT_STRING_t& b, std::uint16_t value, int bits) {
  const std::size_t bytes = static_cast<std::size_t>((bits + 7) / 8);
  b.buf = static_cast<std::uint8_t*>(std::calloc(bytes, 1));
  if (b.buf == nullptr) {
    throw std::bad_alloc();
  }
  b.size = static_cast<int>(bytes);
  b.bits_unused = static_cast<int>(bytes * 8) - bits;
  const unsigned aligned = static_cast<unsigned>(value) << (bytes * 8 - static_cast<unsigned>(bits));
  for (std::size_t i = 0; i < bytes; ++i) {
    b.buf[i] = static_cast<std::uint8_t>(aligned >> (8 * (bytes - 1 - i)));
  }
}

inline std::uint16_t from_bits(const BIT_STRING_t& b) {
  unsigned v = 0;
  const int n = b.size < 3 ? b.size : 2;
  for (int i = 0; i < n; ++i) {
    v = (v << 8) | b.buf[i];
  }
  const int bits = n * 8 - (n == b.size ? b.bits_unused : 0);
  return static_cast<std::uint16_t>(v >> (n * 8 - bits));
}

template <class List, class Item>
void add(List& list, Item* item) {
  if (ASN_SEQUENCE_ADD(&list, item) != 0) {
    throw std::bad_alloc();
  }
}

template <class T>
core::Status check_constraints(asn_TYPE_descriptor_t& td, const T* value) {
  char why[256] = {0};
  std::size_t len = sizeof(why);
  if (asn_check_constraints(&td, value, why, &len) != 0) {
    return core::make_error(std::string(td.name) + ": " + why);
  }
  return core::Ok{};
}

template <class T>
core::Result<std::vector<std::uint8_t>> encode_uper(asn_TYPE_descriptor_t& td, const T* value) {
  if (auto ok = check_constraints(td, value); !ok) {
    return ok.error();
  }
  void* buffer = nullptr;
  const ssize_t n = uper_encode_to_new_buffer(&td, nullptr, const_cast<T*>(value), &buffer);
  if (n < 0) {
    return core::make_error(std::string(td.name) + ": UPER encoding failed");
  }
  std::vector<std::uint8_t> out(static_cast<std::uint8_t*>(buffer), static_cast<std::uint8_t*>(buffer) + n);
  std::free(buffer);
  return out;
}

// Decodes one value; bytes after it (padding some forwarders append) are
// ignored. `check` then checks every constraint: UPER carries a constrained
// integer in enough bits for its range, so a value beyond the upper bound
// decodes although it is not a valid message. (asn1c 0.9.28's checker
// ignores the extension marker of an extensible SIZE, which MapData uses in
// LaneAttributes-Vehicle, so MAP is not checked this way.)
enum class Check { kConstraints, kNone };
template <class T>
core::Status decode_uper(asn_TYPE_descriptor_t& td, AsnOwned<T>& out, const std::uint8_t* data, std::size_t size,
                         Check check) {
  asn_codec_ctx_t ctx{};
  ctx.max_stack_size = 64 * 1024;  // nesting bound for hostile input
  const asn_dec_rval_t r = uper_decode_complete(&ctx, &td, reinterpret_cast<void**>(out.out()), data, size);
  if (r.code != RC_OK) {
    return core::make_error(std::string(td.name) + ": not a valid UPER encoding (" + std::to_string(size) +
                            " bytes, failed after " + std::to_string(r.consumed) + ")");
  }
  return check == Check::kConstraints ? check_constraints(td, out.get()) : core::Status(core::Ok{});
}

}  // namespace vil::j2735::detail
