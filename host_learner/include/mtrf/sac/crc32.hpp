#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF: the zlib /
// PNG checksum). crc32("123456789") == 0xCBF43926.
#include <cstddef>
#include <cstdint>

namespace mtrf::sac {

// Continues a running checksum: crc32(b, nb, crc32(a, na)) == crc32 of a followed by b.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace mtrf::sac
