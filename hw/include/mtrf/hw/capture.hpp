#pragma once
// Bus capture in the candump log format (`candump -l`), readable by can-utils' offline tools
// (log2asc, canplayer, ...):
//   (1700000000.123456) can0 123#DEADBEEF          classic, 11-bit id as 3 hex digits
//   (1700000000.123456) can0 12345678#11            classic, 29-bit id as 8 hex digits
//   (1700000000.123456) can1 080##1001122...        CAN FD: '##', one hex digit of flags
//                                                   (CANFD_BRS=1, CANFD_ESI=2), then the data
// Timestamps are Frame::timestamp_ns (CLOCK_REALTIME) in seconds with 6 decimals.

#include <cstdio>
#include <span>
#include <string>
#include <string_view>

#include "mtrf/hw/frame.hpp"

namespace mtrf::hw {

// Longest line: "(" 20 "." 6 ") " iface(15) " " 8 "##" 1 + 128 hex + "\n" + NUL.
inline constexpr std::size_t kCandumpLineMax = 200;

// Formats one frame as a candump log line ending in '\n' into `buf`. Returns the length written
// (without NUL), or 0 if `buf` is too small. RT-safe: no allocation.
std::size_t format_candump_line_rt(const Frame& f, std::string_view iface,
                                   std::span<char> buf) noexcept;

// Writes a capture file. Set-up and writing are not real-time (buffered stdio); an RT thread hands
// frames to a non-RT thread that owns the writer.
class CaptureWriter {
 public:
  // Creates/truncates `path`; throws std::runtime_error naming the path and errno text.
  explicit CaptureWriter(const std::string& path);
  ~CaptureWriter();
  CaptureWriter(const CaptureWriter&) = delete;
  CaptureWriter& operator=(const CaptureWriter&) = delete;

  void write(const Frame& f, std::string_view iface);
  void flush();
  std::size_t frames_written() const noexcept { return frames_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::size_t frames_ = 0;
};

}  // namespace mtrf::hw
