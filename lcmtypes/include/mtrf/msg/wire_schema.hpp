#pragma once
// A description of each type's LCM wire layout, used to check a datagram's shape before the
// generated decoder runs. lcm-gen 1.3.1's decoders resize arrays to the received size field
// before checking that the bytes exist (and compute byte counts in a 32-bit int that can
// overflow), so a hostile size field could make them allocate gigabytes or read out of bounds.
// walk() reads only the size fields, allocates nothing, and rejects any datagram whose sizes are
// negative, above the limits in layout.hpp, or larger than the bytes received.
//
// The schemas are written by hand next to each type's validator; tests/lcmtypes checks every one
// against the generated encoder (same byte count for random sizes), so a .lcm edit that is not
// mirrored here fails the tests.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace mtrf::msg::wire {

enum class Kind : uint8_t { i8, i16, i32, i64, f32, f64, boolean, byte, string };

struct Field {
  const char* name;
  Kind kind;
  int fixed_count;  // elements when size_field < 0 (1 for scalars)
  int size_field;   // index in the schema of the int32 field giving the count, or -1
};

struct Schema {
  const char* type_name;
  int64_t fingerprint;  // the generated T::getHash()
  std::span<const Field> fields;
};

// Checks `size` bytes at `data` hold exactly one well-formed message of `schema` (fingerprint
// first). Returns "" when well-formed, otherwise the reason.
std::string walk(const Schema& schema, const void* data, std::size_t size);

}  // namespace mtrf::msg::wire
