#include "mtrf/msg/auth.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <vector>

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

namespace mtrf::msg {
namespace {

using Tag = std::array<uint8_t, 32>;

template <class Msg>
Tag compute_tag(Msg m, const AuthKey& key) {
  std::memset(m.auth_tag, 0, sizeof(m.auth_tag));
  std::vector<uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  Tag tag{};
  unsigned int len = 0;
  HMAC(EVP_sha256(), key.secret().data(), static_cast<int>(key.secret().size()), bytes.data(),
       bytes.size(), tag.data(), &len);
  return tag;
}

template <class Msg>
void sign_impl(Msg& m, const AuthKey& key) {
  if (!key.enabled()) {
    std::memset(m.auth_tag, 0, sizeof(m.auth_tag));
    return;
  }
  const Tag tag = compute_tag(m, key);
  std::memcpy(m.auth_tag, tag.data(), tag.size());
}

template <class Msg>
bool verify_impl(const Msg& m, const AuthKey& key) {
  if (!key.enabled()) return true;
  const Tag tag = compute_tag(m, key);
  return CRYPTO_memcmp(tag.data(), m.auth_tag, tag.size()) == 0;
}

}  // namespace

AuthKey AuthKey::load(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw std::runtime_error(path + ": cannot read the authentication key (does it exist?)");
  }
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof(mode), "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::runtime_error(path + ": authentication key has mode " + mode +
                             ": must be 0600 (chmod 600 " + path + ")");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error(path + ": cannot read the authentication key");
  const std::string secret = text.str();
  if (secret.size() < kMinKeyBytes) {
    throw std::runtime_error(path + ": authentication key has " + std::to_string(secret.size()) +
                             " bytes: needs at least " + std::to_string(kMinKeyBytes));
  }
  return from_bytes(secret);
}

AuthKey AuthKey::disabled() {
  return AuthKey();
}

AuthKey AuthKey::from_bytes(const std::string& secret) {
  if (secret.size() < kMinKeyBytes) {
    throw std::invalid_argument("authentication key needs at least " +
                                std::to_string(kMinKeyBytes) + " bytes");
  }
  AuthKey k;
  k.enabled_ = true;
  k.secret_ = secret;
  return k;
}

void sign(action_t& m, const AuthKey& key) {
  sign_impl(m, key);
}
void sign(command_t& m, const AuthKey& key) {
  sign_impl(m, key);
}
bool verify(const action_t& m, const AuthKey& key) {
  return verify_impl(m, key);
}
bool verify(const command_t& m, const AuthKey& key) {
  return verify_impl(m, key);
}

}  // namespace mtrf::msg
