#include "mtrf/sac/checkpoint.hpp"

#include <bit>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "mtrf/sac/crc32.hpp"
#include "mtrf/sac/sac_agent.hpp"

namespace mtrf::sac {
namespace {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");

constexpr char kMagic[8] = {'M', 'T', 'R', 'F', 'S', 'A', 'C', 'K'};
constexpr std::size_t kHeaderBytes = 24;  // magic, u32 version, u32 record count, u64 payload bytes
constexpr std::size_t kCrcBytes = 4;
constexpr std::size_t kRecordHeaderBytes = 16;  // u32 name length, u8 type, 3 pad, u64 count

std::size_t pad8(std::size_t n) {
  return (n + 7) & ~std::size_t{7};
}

std::size_t element_bytes(RecordType type) {
  return type == RecordType::kF32 ? 4 : 8;
}

const char* type_name(RecordType type) {
  switch (type) {
    case RecordType::kF32: return "float32";
    case RecordType::kI64: return "int64";
    case RecordType::kU64: return "uint64";
  }
  return "unknown";
}

template <typename T>
void put(std::vector<std::uint8_t>& out, std::size_t at, const T& value) {
  std::memcpy(out.data() + at, &value, sizeof value);
}

template <typename T>
T get(const std::vector<std::uint8_t>& in, std::size_t at) {
  T value;
  std::memcpy(&value, in.data() + at, sizeof value);
  return value;
}

}  // namespace

void CheckpointWriter::add(const std::string& name, RecordType type, const void* data,
                           std::uint64_t count) {
  for (const auto& n : names_) {
    if (n == name) throw CheckpointError("checkpoint writer: record '" + name + "' added twice");
  }
  names_.push_back(name);
  const std::size_t at = payload_.size();
  const std::size_t data_bytes = count * element_bytes(type);
  payload_.resize(at + kRecordHeaderBytes + pad8(name.size()) + pad8(data_bytes), 0);
  put(payload_, at, static_cast<std::uint32_t>(name.size()));
  put(payload_, at + 4, static_cast<std::uint8_t>(type));
  put(payload_, at + 8, count);
  std::memcpy(payload_.data() + at + kRecordHeaderBytes, name.data(), name.size());
  if (data_bytes > 0) {
    std::memcpy(payload_.data() + at + kRecordHeaderBytes + pad8(name.size()), data, data_bytes);
  }
}

void CheckpointWriter::add_f32(const std::string& name, std::span<const float> values) {
  add(name, RecordType::kF32, values.data(), values.size());
}
void CheckpointWriter::add_i64(const std::string& name, std::span<const std::int64_t> values) {
  add(name, RecordType::kI64, values.data(), values.size());
}
void CheckpointWriter::add_u64(const std::string& name, std::span<const std::uint64_t> values) {
  add(name, RecordType::kU64, values.data(), values.size());
}

std::vector<std::uint8_t> CheckpointWriter::bytes() const {
  std::vector<std::uint8_t> out(kHeaderBytes + payload_.size() + kCrcBytes, 0);
  std::memcpy(out.data(), kMagic, sizeof kMagic);
  put(out, 8, CheckpointReader::kVersion);
  put(out, 12, static_cast<std::uint32_t>(names_.size()));
  put(out, 16, static_cast<std::uint64_t>(payload_.size()));
  std::memcpy(out.data() + kHeaderBytes, payload_.data(), payload_.size());
  put(out, kHeaderBytes + payload_.size(), crc32(out.data(), kHeaderBytes + payload_.size()));
  return out;
}

void CheckpointWriter::write_file(const std::string& path) const {
  const auto image = bytes();
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw CheckpointError("checkpoint '" + path + "': cannot create '" + tmp +
                          "': " + std::strerror(errno));
  }
  std::size_t written = 0;
  while (written < image.size()) {
    const ssize_t n = ::write(fd, image.data() + written, image.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    written += static_cast<std::size_t>(n);
  }
  const bool ok = written == image.size() && ::fsync(fd) == 0;
  const std::string reason = ok ? "" : std::strerror(errno);
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw CheckpointError("checkpoint '" + path +
                          "': write failed: " + (reason.empty() ? std::strerror(errno) : reason));
  }
  // Make the rename itself durable.
  const auto dir = std::filesystem::path(path).parent_path();
  const int dir_fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

CheckpointReader CheckpointReader::from_bytes(std::vector<std::uint8_t> bytes,
                                              const std::string& source) {
  const std::string where = "checkpoint '" + source + "': ";
  if (bytes.size() < kHeaderBytes + kCrcBytes) {
    throw CheckpointError(where + "truncated: " + std::to_string(bytes.size()) +
                          " bytes is shorter than the header");
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw CheckpointError(where + "bad magic: not an MTRF SAC checkpoint");
  }
  const auto version = get<std::uint32_t>(bytes, 8);
  if (version != kVersion) {
    throw CheckpointError(where + "format version " + std::to_string(version) +
                          ", this build reads version " + std::to_string(kVersion));
  }
  const auto record_count = get<std::uint32_t>(bytes, 12);
  const auto payload_bytes = get<std::uint64_t>(bytes, 16);
  if (payload_bytes != bytes.size() - kHeaderBytes - kCrcBytes) {
    throw CheckpointError(where + "truncated or padded: header declares " +
                          std::to_string(payload_bytes) + " payload bytes, file has " +
                          std::to_string(bytes.size() - kHeaderBytes - kCrcBytes));
  }
  const auto stored_crc = get<std::uint32_t>(bytes, kHeaderBytes + payload_bytes);
  if (crc32(bytes.data(), kHeaderBytes + payload_bytes) != stored_crc) {
    throw CheckpointError(where + "checksum mismatch: the file is corrupt");
  }
  CheckpointReader reader;
  reader.source_ = source;
  std::size_t at = kHeaderBytes;
  const std::size_t end = kHeaderBytes + payload_bytes;
  for (std::uint32_t r = 0; r < record_count; ++r) {
    if (end - at < kRecordHeaderBytes) throw CheckpointError(where + "malformed record table");
    const auto name_len = get<std::uint32_t>(bytes, at);
    const auto type = static_cast<RecordType>(get<std::uint8_t>(bytes, at + 4));
    const auto count = get<std::uint64_t>(bytes, at + 8);
    if (type != RecordType::kF32 && type != RecordType::kI64 && type != RecordType::kU64) {
      throw CheckpointError(where + "record " + std::to_string(r) + " has unknown type");
    }
    const std::size_t name_at = at + kRecordHeaderBytes;
    if (name_len > end - name_at || count > (end - name_at) / element_bytes(type)) {
      throw CheckpointError(where + "record " + std::to_string(r) + " overruns the payload");
    }
    const std::size_t data_at = name_at + pad8(name_len);
    const std::size_t next = data_at + pad8(count * element_bytes(type));
    if (next > end)
      throw CheckpointError(where + "record " + std::to_string(r) + " overruns the payload");
    std::string name(reinterpret_cast<const char*>(bytes.data() + name_at), name_len);
    if (!reader.records_.emplace(name, Record{type, count, data_at}).second) {
      throw CheckpointError(where + "record '" + name + "' appears twice");
    }
    at = next;
  }
  if (at != end) throw CheckpointError(where + "payload has trailing bytes after the last record");
  reader.bytes_ = std::move(bytes);
  return reader;
}

CheckpointReader CheckpointReader::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("checkpoint '" + path + "': cannot open: " + std::strerror(errno));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  return from_bytes(std::move(bytes), path);
}

const CheckpointReader::Record& CheckpointReader::find(const std::string& name, RecordType type,
                                                       std::int64_t expected) const {
  const auto it = records_.find(name);
  const std::string where = "checkpoint '" + source_ + "': record '" + name + "' ";
  if (it == records_.end()) throw CheckpointError(where + "is missing");
  if (it->second.type != type) {
    throw CheckpointError(where + "is " + type_name(it->second.type) + ", expected " +
                          type_name(type));
  }
  if (expected >= 0 && it->second.count != static_cast<std::uint64_t>(expected)) {
    throw CheckpointError(where + "has " + std::to_string(it->second.count) + " values, expected " +
                          std::to_string(expected) +
                          ": the checkpoint was written for another network shape");
  }
  return it->second;
}

// Records start 8-byte aligned within a vector whose storage comes from operator new (aligned to
// at least 16), so these reinterpret_casts yield properly aligned arrays.
std::span<const float> CheckpointReader::f32(const std::string& name, std::int64_t expected) const {
  const auto& r = find(name, RecordType::kF32, expected);
  return {reinterpret_cast<const float*>(bytes_.data() + r.offset), r.count};
}
std::span<const std::int64_t> CheckpointReader::i64(const std::string& name,
                                                    std::int64_t expected) const {
  const auto& r = find(name, RecordType::kI64, expected);
  return {reinterpret_cast<const std::int64_t*>(bytes_.data() + r.offset), r.count};
}
std::span<const std::uint64_t> CheckpointReader::u64(const std::string& name,
                                                     std::int64_t expected) const {
  const auto& r = find(name, RecordType::kU64, expected);
  return {reinterpret_cast<const std::uint64_t*>(bytes_.data() + r.offset), r.count};
}

namespace {

std::span<const float> view(const Vector& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

std::vector<std::int64_t> architecture(const SacConfig& c) {
  std::vector<std::int64_t> arch{c.obs_dim, c.act_dim};
  arch.insert(arch.end(), c.hidden.begin(), c.hidden.end());
  return arch;
}

std::string describe(std::span<const std::int64_t> arch) {
  std::string s =
      "obs " + std::to_string(arch[0]) + ", act " + std::to_string(arch[1]) + ", hidden ";
  for (std::size_t i = 2; i < arch.size(); ++i) s += (i > 2 ? "x" : "") + std::to_string(arch[i]);
  return s;
}

void save_adam(const Adam& adam, CheckpointWriter& out, const std::string& name) {
  out.add_f32(name + ".adam_m", view(adam.m()));
  out.add_f32(name + ".adam_v", view(adam.v()));
  const std::int64_t t = adam.t();
  out.add_i64(name + ".adam_t", {&t, 1});
}

// Copies a checked span into a vector.
void assign(Vector& dst, std::span<const float> src) {
  dst = Eigen::Map<const Vector>(src.data(), static_cast<Eigen::Index>(src.size()));
}

}  // namespace

void save_agent(const SacAgent& agent, CheckpointWriter& out, const std::string& prefix) {
  const auto arch = architecture(agent.config());
  out.add_i64(prefix + "architecture", arch);
  out.add_f32(prefix + "actor.params", view(agent.actor().params()));
  out.add_f32(prefix + "q1.params", view(agent.q1().params()));
  out.add_f32(prefix + "q2.params", view(agent.q2().params()));
  out.add_f32(prefix + "q1_target.params", view(agent.q1_target().params()));
  out.add_f32(prefix + "q2_target.params", view(agent.q2_target().params()));
  out.add_f32(prefix + "log_alpha", view(agent.log_alpha()));
  save_adam(agent.actor_optimizer(), out, prefix + "actor");
  save_adam(agent.q1_optimizer(), out, prefix + "q1");
  save_adam(agent.q2_optimizer(), out, prefix + "q2");
  save_adam(agent.alpha_optimizer(), out, prefix + "alpha");
  const std::int64_t updates = agent.updates();
  out.add_i64(prefix + "updates", {&updates, 1});
  const auto& rng = agent.rng().state();
  const std::uint64_t rng_words[6] = {rng.s[0],
                                      rng.s[1],
                                      rng.s[2],
                                      rng.s[3],
                                      std::bit_cast<std::uint32_t>(rng.cached_normal),
                                      rng.has_cached_normal ? 1u : 0u};
  out.add_u64(prefix + "rng", rng_words);
}

void load_agent(SacAgent& agent, const CheckpointReader& in, const std::string& prefix) {
  const auto want = architecture(agent.config());
  const auto have = in.i64(prefix + "architecture");
  if (!std::equal(want.begin(), want.end(), have.begin(), have.end())) {
    throw CheckpointError("checkpoint '" + in.source() + "': written for " + describe(have) +
                          "; this agent has " + describe(want));
  }
  // Look everything up (and so check every length) before changing the agent.
  const auto size_of = [](const Vector& v) { return static_cast<std::int64_t>(v.size()); };
  const auto actor = in.f32(prefix + "actor.params", size_of(agent.actor().params()));
  const auto q1 = in.f32(prefix + "q1.params", size_of(agent.q1().params()));
  const auto q2 = in.f32(prefix + "q2.params", size_of(agent.q2().params()));
  const auto q1t = in.f32(prefix + "q1_target.params", size_of(agent.q1().params()));
  const auto q2t = in.f32(prefix + "q2_target.params", size_of(agent.q2().params()));
  const auto log_alpha = in.f32(prefix + "log_alpha", 1);
  struct AdamRecords {
    Adam* adam;
    std::span<const float> m, v;
    std::int64_t t;
  };
  std::vector<AdamRecords> adams;
  for (auto [name, adam] :
       {std::pair{"actor", &agent.actor_optimizer()}, std::pair{"q1", &agent.q1_optimizer()},
        std::pair{"q2", &agent.q2_optimizer()}, std::pair{"alpha", &agent.alpha_optimizer()}}) {
    const std::string base = prefix + name;
    adams.push_back({adam, in.f32(base + ".adam_m", size_of(adam->m())),
                     in.f32(base + ".adam_v", size_of(adam->v())), in.i64(base + ".adam_t", 1)[0]});
  }
  const auto updates = in.i64(prefix + "updates", 1)[0];
  const auto rng_words = in.u64(prefix + "rng", 6);

  assign(agent.actor().params(), actor);
  assign(agent.q1().params(), q1);
  assign(agent.q2().params(), q2);
  assign(agent.q1_target().params(), q1t);
  assign(agent.q2_target().params(), q2t);
  assign(agent.log_alpha(), log_alpha);
  for (const auto& a : adams) {
    assign(a.adam->m(), a.m);
    assign(a.adam->v(), a.v);
    a.adam->t() = a.t;
  }
  agent.updates() = updates;
  RngState rng;
  for (int i = 0; i < 4; ++i)
    rng.s[static_cast<std::size_t>(i)] = rng_words[static_cast<std::size_t>(i)];
  rng.cached_normal = std::bit_cast<float>(static_cast<std::uint32_t>(rng_words[4]));
  rng.has_cached_normal = rng_words[5] != 0;
  agent.rng().set_state(rng);
}

void save_agent_file(const SacAgent& agent, const std::string& path) {
  CheckpointWriter out;
  save_agent(agent, out);
  out.write_file(path);
}

void load_agent_file(SacAgent& agent, const std::string& path) {
  load_agent(agent, CheckpointReader::from_file(path));
}

}  // namespace mtrf::sac
