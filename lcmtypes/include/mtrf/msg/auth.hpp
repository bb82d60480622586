#pragma once
// Message authentication for action_t and command_t (docs/design.md §5). LCM has none: anyone on the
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

// The secret is wiped from memory (OPENSSL_cleanse) when a key is destroyed or assigned over,
// and the read buffer of load() as soon as the key holds it.
class AuthKey {
 public:
  static constexpr std::size_t kMinKeyBytes = 32;
  static constexpr std::size_t kMaxKeyBytes = 4096;

  // Reads the secret from `path`, opened once: the mode and owner checked are those of the file
  // read (fstat of the open descriptor). Throws std::runtime_error naming the file when it
  // cannot be opened or read, is not a regular file, is readable/writable by group or others,
  // is owned by another user than this process's, or holds fewer than kMinKeyBytes or more than
  // kMaxKeyBytes bytes.
  static AuthKey load(const std::string& path);
  // An explicit "no authentication" key: sign() writes a zero tag, verify() accepts any tag.
  static AuthKey disabled();
  // For tests and key generation: a key from bytes (at least kMinKeyBytes).
  static AuthKey from_bytes(const std::string& secret);

  AuthKey(const AuthKey&) = default;
  AuthKey(AuthKey&&) noexcept = default;
  AuthKey& operator=(const AuthKey& other);
  AuthKey& operator=(AuthKey&& other) noexcept;
  ~AuthKey();

  bool enabled() const { return enabled_; }
  const std::string& secret() const { return secret_; }

 private:
  AuthKey() = default;
  void wipe() noexcept;
  bool enabled_ = false;
  std::string secret_;
};

// Sets m.auth_tag. With a disabled key the tag is all zero. Throws std::runtime_error when
// OpenSSL cannot compute the HMAC: a message is never sent with a tag that was not computed.
void sign(action_t& m, const AuthKey& key);
void sign(command_t& m, const AuthKey& key);

// True when m.auth_tag is the HMAC of m under `key` (always true for a disabled key); false
// when OpenSSL cannot compute the HMAC. Constant time in the tag comparison.
bool verify(const action_t& m, const AuthKey& key);
bool verify(const command_t& m, const AuthKey& key);

}  // namespace mtrf::msg
