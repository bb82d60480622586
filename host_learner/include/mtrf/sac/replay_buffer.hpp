#pragma once
// Fixed-capacity replay buffer with uniform sampling, stored in a memory-mapped file.
//
// Durability contract (file layout in docs/sac.md, "Replay file"):
// - append() writes the record into a slot that holds no committed transition, then publishes the
//   new count with a release store. The mapping is MAP_SHARED, so once append() returns the
//   transition survives the death of the process (SIGKILL, abort) without any flush; a process
//   killed inside append() leaves the previous count and every committed transition intact.
// - sync() (msync + fsync) makes the file durable against an OS crash or power loss as well; call
//   it when checkpointing.
// - Reopening maps the file and validates the 4 KiB header (magic, version, checksum, dims,
//   capacity, file size): O(1), no scan. A mismatch throws ReplayFileError with the reason.
// The file has capacity + 1 slots so the slot being written is never a committed one, even when
// the buffer is full and overwriting its oldest transition.
//
// Single writer; not thread-safe.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "mtrf/sac/rng.hpp"
#include "mtrf/sac/transition_batch.hpp"

namespace mtrf::sac {

class ReplayFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TransitionView {
  std::span<const float> obs;
  std::span<const float> action;
  float reward = 0.0f;
  std::span<const float> next_obs;
  bool done = false;
};

class ReplayBuffer {
 public:
  static constexpr std::uint32_t kVersion = 1;
  static constexpr std::size_t kHeaderBytes = 4096;

  // Opens `path`, creating it (through a temporary file and rename) when it does not exist.
  // An existing file must match obs_dim, act_dim and capacity; otherwise ReplayFileError.
  static ReplayBuffer open_file(const std::string& path, int obs_dim, int act_dim,
                                std::int64_t capacity);
  // Anonymous memory, same layout, nothing on disk (tests, evaluation).
  static ReplayBuffer in_memory(int obs_dim, int act_dim, std::int64_t capacity);

  ReplayBuffer(ReplayBuffer&& other) noexcept;
  ReplayBuffer& operator=(ReplayBuffer&& other) noexcept;
  ReplayBuffer(const ReplayBuffer&) = delete;
  ReplayBuffer& operator=(const ReplayBuffer&) = delete;
  ~ReplayBuffer();

  // Appends one transition (spans of obs_dim, act_dim, obs_dim floats; std::invalid_argument
  // otherwise). When full, the oldest transition is dropped.
  void append(std::span<const float> obs, std::span<const float> action, float reward,
              std::span<const float> next_obs, bool done);

  // Fills `out` with `batch_size` transitions drawn uniformly with replacement. Needs size() > 0.
  void sample(int batch_size, Rng& rng, TransitionBatch& out) const;

  // The i-th stored transition, 0 = oldest. Needs 0 <= i < size().
  TransitionView at(std::int64_t i) const;

  void sync();

  std::int64_t size() const;
  std::int64_t total_appended() const;  // committed appends since the file was created
  std::int64_t capacity() const { return capacity_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  const std::string& path() const { return path_; }  // empty for in_memory()

 private:
  ReplayBuffer() = default;
  void release() noexcept;
  const float* slot(std::uint64_t index) const;
  std::uint64_t slot_of(std::int64_t i) const;

  std::string path_;
  int fd_ = -1;
  void* base_ = nullptr;
  std::size_t mapped_bytes_ = 0;
  int obs_dim_ = 0;
  int act_dim_ = 0;
  std::int64_t capacity_ = 0;
  std::uint64_t slots_ = 0;
  std::size_t record_floats_ = 0;
  std::uint64_t* count_ = nullptr;  // inside the mapping
  float* records_ = nullptr;
};

}  // namespace mtrf::sac
