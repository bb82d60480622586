#include "mtrf/msg/auth.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

namespace mtrf::msg {
namespace {

using Tag = std::array<uint8_t, 32>;

// The HMAC-SHA256 of m with its tag zeroed; false when OpenSSL fails (the tag is then unset).
template <class Msg>
bool compute_tag(Msg m, const AuthKey& key, Tag& tag) {
  std::memset(m.auth_tag, 0, sizeof(m.auth_tag));
  std::vector<uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  if (m.encode(bytes.data(), 0, static_cast<int>(bytes.size())) < 0) return false;
  unsigned int len = 0;
  const unsigned char* out =
      HMAC(EVP_sha256(), key.secret().data(), static_cast<int>(key.secret().size()), bytes.data(),
           bytes.size(), tag.data(), &len);
  return out != nullptr && len == tag.size();
}

template <class Msg>
void sign_impl(Msg& m, const AuthKey& key) {
  std::memset(m.auth_tag, 0, sizeof(m.auth_tag));
  if (!key.enabled()) return;
  Tag tag{};
  if (!compute_tag(m, key, tag))
    throw std::runtime_error("HMAC-SHA256 failed (OpenSSL): the message is not sent");
  std::memcpy(m.auth_tag, tag.data(), tag.size());
}

template <class Msg>
bool verify_impl(const Msg& m, const AuthKey& key) {
  if (!key.enabled()) return true;
  Tag tag{};
  if (!compute_tag(m, key, tag)) return false;
  return CRYPTO_memcmp(tag.data(), m.auth_tag, tag.size()) == 0;
}

std::string octal_mode(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof(text), "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

// Closes the descriptor and wipes the buffer, however load() leaves.
struct KeyFile {
  int fd = -1;
  std::string bytes;
  ~KeyFile() {
    if (fd >= 0) ::close(fd);
    OPENSSL_cleanse(bytes.data(), bytes.size());
  }
};

}  // namespace

AuthKey AuthKey::load(const std::string& path) {
  KeyFile file;
  file.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (file.fd < 0) {
    throw std::runtime_error(path +
                             ": cannot open the authentication key: " + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(file.fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": the authentication key is not a regular file");
  if ((st.st_mode & 077) != 0) {
    throw std::runtime_error(path + ": authentication key has mode " + octal_mode(st.st_mode) +
                             ": must be 0600 (chmod 600 " + path + ")");
  }
  if (st.st_uid != ::geteuid()) {
    throw std::runtime_error(path + ": authentication key is owned by uid " +
                             std::to_string(st.st_uid) + ", not by this process's user (uid " +
                             std::to_string(::geteuid()) + ")");
  }
  if (st.st_size > static_cast<off_t>(kMaxKeyBytes)) {
    throw std::runtime_error(path + ": authentication key has " + std::to_string(st.st_size) +
                             " bytes: at most " + std::to_string(kMaxKeyBytes));
  }
  // Read into a buffer sized once, so no reallocation leaves a copy of the secret behind.
  file.bytes.assign(kMaxKeyBytes + 1, '\0');
  std::size_t n = 0;
  for (;;) {
    const ssize_t r = ::read(file.fd, file.bytes.data() + n, file.bytes.size() - n);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      throw std::runtime_error(path +
                               ": cannot read the authentication key: " + std::strerror(errno));
    }
    if (r == 0) break;
    n += static_cast<std::size_t>(r);
    if (n > kMaxKeyBytes) {
      throw std::runtime_error(path + ": authentication key has more than " +
                               std::to_string(kMaxKeyBytes) + " bytes");
    }
  }
  if (n < kMinKeyBytes) {
    throw std::runtime_error(path + ": authentication key has " + std::to_string(n) +
                             " bytes: needs at least " + std::to_string(kMinKeyBytes));
  }
  AuthKey k;
  k.enabled_ = true;
  k.secret_.assign(file.bytes.data(), n);
  return k;
}

AuthKey& AuthKey::operator=(const AuthKey& other) {
  if (this != &other) {
    wipe();
    enabled_ = other.enabled_;
    secret_ = other.secret_;
  }
  return *this;
}

AuthKey& AuthKey::operator=(AuthKey&& other) noexcept {
  if (this != &other) {
    wipe();
    enabled_ = other.enabled_;
    secret_ = std::move(other.secret_);
    other.wipe();
  }
  return *this;
}

AuthKey::~AuthKey() {
  wipe();
}

void AuthKey::wipe() noexcept {
  OPENSSL_cleanse(secret_.data(), secret_.size());
  secret_.clear();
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
