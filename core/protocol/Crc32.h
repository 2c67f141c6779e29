// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// CRC-32/ISO-HDLC (the zlib/Ethernet CRC) with a slicing-by-8 table: the same
// value as rimu_crc32() of the C99 header, about 8x faster on a desktop CPU.

#include <cstddef>
#include <cstdint>

namespace rimu {
uint32_t crc32(const uint8_t* p, size_t n);
}
