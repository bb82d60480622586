#include "mtrf/hw/capture.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace mtrf::hw {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

}  // namespace

std::size_t format_candump_line_rt(const Frame& f, std::string_view iface,
                                   std::span<char> buf) noexcept {
  if (buf.size() < kCandumpLineMax || iface.size() > 15) return 0;
  const std::int64_t ns = f.timestamp_ns < 0 ? 0 : f.timestamp_ns;
  int n = std::snprintf(buf.data(), buf.size(), "(%lld.%06lld) %.*s ",
                        static_cast<long long>(ns / 1'000'000'000),
                        static_cast<long long>((ns % 1'000'000'000) / 1000),
                        static_cast<int>(iface.size()), iface.data());
  if (n <= 0) return 0;
  std::size_t p = static_cast<std::size_t>(n);
  const std::uint32_t id = f.id();
  const int digits = f.is_extended() ? 8 : 3;
  for (int d = digits - 1; d >= 0; --d) buf[p++] = kHex[(id >> (4 * d)) & 0xf];
  buf[p++] = '#';
  if (f.is_fd()) {
    buf[p++] = '#';
    buf[p++] = kHex[f.can.flags & (CANFD_BRS | CANFD_ESI)];
  } else if ((f.can.can_id & CAN_RTR_FLAG) != 0) {
    buf[p++] = 'R';
  }
  const std::size_t len = f.can.len > CANFD_MAX_DLEN ? CANFD_MAX_DLEN : f.can.len;
  if ((f.can.can_id & CAN_RTR_FLAG) == 0) {
    for (std::size_t i = 0; i < len; ++i) {
      buf[p++] = kHex[f.can.data[i] >> 4];
      buf[p++] = kHex[f.can.data[i] & 0xf];
    }
  }
  buf[p++] = '\n';
  buf[p] = '\0';
  return p;
}

CaptureWriter::CaptureWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("capture file '" + path +
                             "' cannot be opened for writing: " + std::strerror(errno));
  }
}

CaptureWriter::~CaptureWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void CaptureWriter::write(const Frame& f, std::string_view iface) {
  char line[kCandumpLineMax];
  const std::size_t n = format_candump_line_rt(f, iface, line);
  if (n == 0) {
    throw std::invalid_argument("capture: interface name '" + std::string(iface) +
                                "' is longer than 15 characters");
  }
  if (std::fwrite(line, 1, n, file_) != n) {
    throw std::runtime_error("capture file '" + path_ + "': write failed: " + std::strerror(errno));
  }
  ++frames_;
}

void CaptureWriter::flush() {
  std::fflush(file_);
}

}  // namespace mtrf::hw
