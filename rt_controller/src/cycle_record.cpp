#include "mtrf/rt_controller/cycle_record.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

#include "mtrf/safety/types.hpp"

namespace mtrf::rt {
namespace {

std::string missing_joints(uint64_t replied_mask, const robot::Description& d) {
  std::string out;
  int missing = 0;
  for (std::size_t j = 0; j < d.joints.size() && j < 64; ++j) {
    if ((replied_mask >> j) & 1U) continue;
    if (++missing <= 4) out += (out.empty() ? "" : ",") + d.joints[j].name;
  }
  if (missing > 4) out += ",... (" + std::to_string(missing) + " joints)";
  return out;
}

}  // namespace

std::string format_fault_record(const FaultRecord& r, const robot::Description& d) {
  std::string codes;
  for (int k = 1; k < 64; ++k)
    if ((r.fault_bits >> k) & 1U)
      codes += (codes.empty() ? "" : ", ") +
               std::string(safety::to_string(static_cast<safety::FaultCode>(k)));
  // The usual frame counts: the most frequent in the record.
  std::map<uint32_t, int> tx_seen, rx_seen;
  int without_reply = 0, late = 0;
  const uint64_t all = d.joints.size() >= 64 ? ~uint64_t{0} : (uint64_t{1} << d.joints.size()) - 1;
  for (int k = 0; k < r.count; ++k) {
    const CycleRecord& c = r.cycles[static_cast<std::size_t>(k)];
    ++tx_seen[c.tx_frames];
    ++rx_seen[c.rx_frames];
    without_reply += (c.replied_mask & all) != all ? 1 : 0;
    late += c.late_us > 0 ? 1 : 0;
  }
  auto usual = [](const std::map<uint32_t, int>& m) {
    return m.empty() ? 0U
                     : std::max_element(m.begin(), m.end(), [](const auto& a, const auto& b) {
                         return a.second < b.second;
                       })->first;
  };
  const uint32_t tx = usual(tx_seen), rx = usual(rx_seen);
  char line[256];
  std::snprintf(line, sizeof line,
                "FAULT record: cycle %lld (%s), the %d cycles before: %d with a joint's reply "
                "missing, %d late; usually %u frames out, %u in per cycle\n",
                static_cast<long long>(r.fault_cycle), codes.c_str(), r.count, without_reply, late,
                tx, rx);
  std::string out = line;
  for (int k = 0; k < r.count; ++k) {
    const CycleRecord& c = r.cycles[static_cast<std::size_t>(k)];
    if ((c.replied_mask & all) == all && c.tx_frames == tx && c.rx_frames == rx && c.late_us <= 0)
      continue;
    std::snprintf(line, sizeof line, "  cycle %lld: %u out, %u in, %d us late, mode %s%s%s\n",
                  static_cast<long long>(c.cycle), c.tx_frames, c.rx_frames, c.late_us,
                  safety::to_string(static_cast<safety::Mode>(c.mode)),
                  (c.replied_mask & all) == all ? "" : ", no reply from ",
                  missing_joints(c.replied_mask, d).c_str());
    out += line;
  }
  return out;
}

}  // namespace mtrf::rt
