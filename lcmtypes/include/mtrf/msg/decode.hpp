#pragma once
// Safe receive path for every message type: shape check (wire_schema.hpp), generated decode,
// then the type's validator. Nothing is acted on unless all three pass.

#include <cstddef>
#include <exception>
#include <string>

#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"
#include "mtrf/msg/wire_schema.hpp"

namespace mtrf::msg {

// Specialised next to each type's validator (src/<type>.cpp).
template <class Msg>
const wire::Schema& schema_of();

// Decodes `size` bytes into `out`. On rejection `out` is unspecified and the reason says why.
// Decoding into the same `out` again with equal array sizes reuses its storage.
template <class Msg>
Verdict decode(const void* data, std::size_t size, Msg& out) {
  const wire::Schema& schema = schema_of<Msg>();
  if (std::string why = wire::walk(schema, data, size); !why.empty()) {
    return Verdict::reject(std::move(why));
  }
  try {
    if (out.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size)) {
      return Verdict::reject(std::string(schema.type_name) + ": decoder rejected the bytes");
    }
  } catch (const std::exception& e) {
    return Verdict::reject(std::string(schema.type_name) + ": decoder failed: " + e.what());
  }
  return {};
}

}  // namespace mtrf::msg
