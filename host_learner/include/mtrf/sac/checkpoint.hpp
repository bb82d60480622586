#pragma once
// Versioned, checksummed binary checkpoints (layout in docs/sac.md, "Checkpoint file").
//
// A checkpoint is a list of named records (float32, int64 or uint64 arrays) behind a fixed
// header and followed by a CRC-32 of everything before it. CheckpointReader validates magic,
// version, declared size and checksum before giving out any record, so a truncated or corrupted
// file is refused as a whole, with the reason, before anything is loaded.
// save_agent() / load_agent() store a SacAgent: weights of all five networks, Adam moments and
// step counts, log alpha, the update counter and the RNG state. load_agent() checks every record
// against the agent first and changes nothing when one does not fit.
#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace mtrf::sac {

class SacAgent;

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class RecordType : std::uint8_t { kF32 = 1, kI64 = 2, kU64 = 3 };

class CheckpointWriter {
 public:
  void add_f32(const std::string& name, std::span<const float> values);
  void add_i64(const std::string& name, std::span<const std::int64_t> values);
  void add_u64(const std::string& name, std::span<const std::uint64_t> values);

  // The complete file image: header, records, CRC-32.
  std::vector<std::uint8_t> bytes() const;
  // Writes `path` atomically: `path`.tmp, fsync, rename, fsync of the directory.
  void write_file(const std::string& path) const;

 private:
  void add(const std::string& name, RecordType type, const void* data, std::uint64_t count);
  std::vector<std::uint8_t> payload_;
  std::vector<std::string> names_;
};

class CheckpointReader {
 public:
  static constexpr std::uint32_t kVersion = 1;

  // Throws CheckpointError naming `source` and the reason (truncated, bad magic, unsupported
  // version, checksum mismatch, malformed or duplicate record).
  static CheckpointReader from_bytes(std::vector<std::uint8_t> bytes, const std::string& source);
  static CheckpointReader from_file(const std::string& path);

  bool has(const std::string& name) const { return records_.count(name) != 0; }
  // Each throws CheckpointError when the record is missing, of another type, or (when
  // expected_count >= 0) of another length.
  std::span<const float> f32(const std::string& name, std::int64_t expected_count = -1) const;
  std::span<const std::int64_t> i64(const std::string& name,
                                    std::int64_t expected_count = -1) const;
  std::span<const std::uint64_t> u64(const std::string& name,
                                     std::int64_t expected_count = -1) const;
  const std::string& source() const { return source_; }

 private:
  struct Record {
    RecordType type;
    std::uint64_t count;
    std::size_t offset;  // into bytes_, 8-byte aligned
  };
  const Record& find(const std::string& name, RecordType type, std::int64_t expected) const;

  std::string source_;
  std::vector<std::uint8_t> bytes_;
  std::map<std::string, Record> records_;
};

// Records under `prefix` (e.g. "task3/") so several agents can share one checkpoint.
void save_agent(const SacAgent& agent, CheckpointWriter& out, const std::string& prefix = "");
void load_agent(SacAgent& agent, const CheckpointReader& in, const std::string& prefix = "");
void save_agent_file(const SacAgent& agent, const std::string& path);
void load_agent_file(SacAgent& agent, const std::string& path);

}  // namespace mtrf::sac
