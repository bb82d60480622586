#include "mtrf/msg/wire_schema.hpp"

#include <array>
#include <cstring>

#include "mtrf/msg/layout.hpp"

namespace mtrf::msg::wire {
namespace {

constexpr int kMaxFields = 64;

int element_bytes(Kind kind) {
  switch (kind) {
    case Kind::i8:
    case Kind::boolean:
    case Kind::byte: return 1;
    case Kind::i16: return 2;
    case Kind::i32:
    case Kind::f32: return 4;
    case Kind::i64:
    case Kind::f64: return 8;
    case Kind::string: return 0;  // variable
  }
  return 0;
}

int64_t read_be(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  // Sign-extend from `bytes` bytes.
  const int shift = 64 - 8 * bytes;
  return static_cast<int64_t>(v << shift) >> shift;
}

std::string prefix(const Schema& schema, const Field& field) {
  return std::string(schema.type_name) + "." + field.name;
}

}  // namespace

std::string walk(const Schema& schema, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const uint8_t*>(data);
  if (size > static_cast<std::size_t>(kMaxMessageBytes)) {
    return std::string(schema.type_name) + ": " + std::to_string(size) +
           " bytes: larger than the limit of " + std::to_string(kMaxMessageBytes);
  }
  if (schema.fields.size() > kMaxFields) return std::string(schema.type_name) + ": schema too long";
  if (size < 8)
    return std::string(schema.type_name) + ": " + std::to_string(size) +
           " bytes: truncated fingerprint";
  if (read_be(bytes, 8) != schema.fingerprint) {
    return std::string(schema.type_name) + ": fingerprint mismatch (another type or version)";
  }

  std::array<int64_t, kMaxFields> scalar_value{};  // value of each int32 scalar read so far
  std::size_t pos = 8;
  for (std::size_t f = 0; f < schema.fields.size(); ++f) {
    const Field& field = schema.fields[f];
    int64_t count = field.fixed_count;
    if (field.size_field >= 0) {
      count = scalar_value[static_cast<std::size_t>(field.size_field)];
      if (count < 0 || count > kMaxArrayLength) {
        return prefix(schema, field) + ": size " + std::to_string(count) + " outside [0, " +
               std::to_string(kMaxArrayLength) + "]";
      }
    }
    if (field.kind == Kind::string) {
      for (int64_t e = 0; e < count; ++e) {
        if (size - pos < 4) return prefix(schema, field) + ": truncated";
        const int64_t len = read_be(bytes + pos, 4);
        pos += 4;
        if (len < 1 || len > kMaxStringLength) {
          return prefix(schema, field) + ": string length " + std::to_string(len) +
                 " outside [1, " + std::to_string(kMaxStringLength) + "]";
        }
        if (size - pos < static_cast<std::size_t>(len))
          return prefix(schema, field) + ": truncated";
        if (bytes[pos + static_cast<std::size_t>(len) - 1] != 0) {
          return prefix(schema, field) + ": string not NUL-terminated";
        }
        if (std::memchr(bytes + pos, 0, static_cast<std::size_t>(len) - 1) != nullptr) {
          return prefix(schema, field) + ": string contains NUL";
        }
        pos += static_cast<std::size_t>(len);
      }
      continue;
    }
    const std::size_t need =
        static_cast<std::size_t>(count) * static_cast<std::size_t>(element_bytes(field.kind));
    if (size - pos < need) {
      return prefix(schema, field) + ": truncated (" + std::to_string(size) + " bytes)";
    }
    if (field.kind == Kind::i32 && count == 1) scalar_value[f] = read_be(bytes + pos, 4);
    pos += need;
  }
  if (pos != size) {
    return std::string(schema.type_name) + ": " + std::to_string(size - pos) + " trailing bytes";
  }
  return {};
}

}  // namespace mtrf::msg::wire
