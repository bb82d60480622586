#pragma once
// The one call a receiver makes: decode_and_validate(bytes, size, layout, out).

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/messages.hpp"

namespace mtrf::msg {

// decode() followed by the type's validate(out, layout). A message is trusted only when this
// returns ok; otherwise the receiver counts the rejection and keeps its previous input.
template <class Msg>
Verdict decode_and_validate(const void* data, std::size_t size, const Layout& layout, Msg& out) {
  if (Verdict v = decode(data, size, out); !v) return v;
  return validate(out, layout);
}

}  // namespace mtrf::msg
