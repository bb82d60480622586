#pragma once
// Message authentication for action_t and command_t (DESIGN.md §5). LCM has none: anyone on the
// multicast group could move the robot. Each such message carries an HMAC-SHA256 tag over its
// LCM encoding with the tag field zeroed, keyed by a per-deployment secret read from a file that
// only its owner may read (mode 0600). A deployment may switch authentication off explicitly
// (AuthKey::disabled(), config `auth: off`), never silently: a missing or unsafe key file is an
// error, not a fallback.

#include <array>
#include <cstdint>
#include <string>

#include <mtrf/action_t.hpp>
#include <mtrf/command_t.hpp>

namespace mtrf::msg {

class AuthKey {
 public:
  static constexpr std::size_t kMinKeyBytes = 32;

  // Reads the secret from `path`. Throws std::runtime_error naming the file when it cannot be
  // read, is shorter than kMinKeyBytes, or is readable/writable by group or others.
  static AuthKey load(const std::string& path);
  // An explicit "no authentication" key: sign() writes a zero tag, verify() accepts any tag.
  static AuthKey disabled();
  // For tests and key generation: a key from bytes (at least kMinKeyBytes).
  static AuthKey from_bytes(const std::string& secret);

  bool enabled() const { return enabled_; }
  const std::string& secret() const { return secret_; }

 private:
  AuthKey() = default;
  bool enabled_ = false;
  std::string secret_;
};

// Sets m.auth_tag. With a disabled key the tag is all zero.
void sign(action_t& m, const AuthKey& key);
void sign(command_t& m, const AuthKey& key);

// True when m.auth_tag is the HMAC of m under `key` (always true for a disabled key). Constant
// time in the tag comparison.
bool verify(const action_t& m, const AuthKey& key);
bool verify(const command_t& m, const AuthKey& key);

}  // namespace mtrf::msg
