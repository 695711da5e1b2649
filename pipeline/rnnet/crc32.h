// CRC-32 (IEEE 802.3, the polynomial and conventions of zlib's crc32) for model-file checksums.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rig::rnnet {

uint32_t crc32(const void* data, size_t size, uint32_t previous = 0);

}  // namespace rig::rnnet
