// SPDX-License-Identifier: GPL-3.0-or-later
#include "protocol/Crc32.h"

#include <array>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace rimu {
namespace {
// Slicing-by-8 (Kounavis & Berry, "A Systematic Approach to Building High
// Performance Software-based CRC Generators", ISCC 2005), reflected polynomial
// 0xEDB88320.
struct Tables {
  std::array<std::array<uint32_t, 256>, 8> t{};
  constexpr Tables() {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
      t[0][i] = c;
    }
    for (uint32_t i = 0; i < 256; ++i)
      for (int s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFFu];
  }
};
constexpr Tables kTables;
}  // namespace

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define RIMU_CRC_CLMUL 1
// Carry-less multiplication folding (V. Gopal et al., "Fast CRC Computation
// for Generic Polynomials Using PCLMULQDQ Instruction", Intel white paper
// 323102, 2009), for the reflected polynomial 0xEDB88320: 16 bytes per fold
// with x^(128+32) and x^(128-32) mod P, then 128 -> 64 -> 32 bits and a
// Barrett reduction (mu = x^64 / P). Constants as in that paper's reflected
// derivation: R3 = 0x1751997d0, R4 = 0x0ccaa009e, R5 = 0x163cd6124,
// P' = 0x1db710641, mu' = 0x1f7011641. n >= 16 and a multiple of 16;
// c is the running (not yet inverted) CRC.
namespace {
__attribute__((target("pclmul,sse4.1"))) uint32_t foldClmul(uint32_t c, const uint8_t* p,
                                                               size_t n) {
  const __m128i k43 = _mm_set_epi64x(0x0ccaa009eLL, 0x1751997d0LL);  // high R4, low R3
  __m128i x = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
                            _mm_cvtsi32_si128(static_cast<int>(c)));
  p += 16;
  n -= 16;
  for (; n >= 16; p += 16, n -= 16) {
    const __m128i lo = _mm_clmulepi64_si128(x, k43, 0x00);
    const __m128i hi = _mm_clmulepi64_si128(x, k43, 0x11);
    x = _mm_xor_si128(_mm_xor_si128(lo, hi),
                      _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
  }
  // 128 -> 64 bits: R4 times the low half, added to the high half.
  x = _mm_xor_si128(_mm_srli_si128(x, 8), _mm_clmulepi64_si128(x, k43, 0x10));
  // 64 -> 32 bits with R5.
  const __m128i mask32 = _mm_set_epi32(0, 0, 0, -1);
  const __m128i k5 = _mm_set_epi64x(0, 0x163cd6124LL);
  x = _mm_xor_si128(_mm_clmulepi64_si128(_mm_and_si128(x, mask32), k5, 0x00),
                    _mm_srli_si128(x, 4));
  // Barrett reduction to the 32-bit remainder.
  const __m128i ku = _mm_set_epi64x(0x1f7011641LL, 0x1db710641LL);  // high mu', low P'
  __m128i q = _mm_clmulepi64_si128(_mm_and_si128(x, mask32), ku, 0x10);
  q = _mm_clmulepi64_si128(_mm_and_si128(q, mask32), ku, 0x00);
  return static_cast<uint32_t>(_mm_extract_epi32(_mm_xor_si128(q, x), 1));
}
}  // namespace
#endif

uint32_t crc32(const uint8_t* p, size_t n) {
  const auto& t = kTables.t;
  uint32_t c = 0xFFFFFFFFu;
#ifdef RIMU_CRC_CLMUL
  static const bool clmul = __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("sse4.1");
  if (clmul && n >= 32) {
    const size_t m = n & ~size_t(15);
    c = foldClmul(c, p, m);
    p += m;
    n -= m;
  }
#endif
  while (n >= 8) {
    uint32_t lo = 0, hi = 0;
    std::memcpy(&lo, p, 4);  // little-endian host assumed (x86-64, ARM LE)
    std::memcpy(&hi, p + 4, 4);
    lo ^= c;
    c = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^
        t[3][hi & 0xFF] ^ t[2][(hi >> 8) & 0xFF] ^ t[1][(hi >> 16) & 0xFF] ^ t[0][hi >> 24];
    p += 8;
    n -= 8;
  }
  while (n--) c = (c >> 8) ^ t[0][(c ^ *p++) & 0xFFu];
  return c ^ 0xFFFFFFFFu;
}

}  // namespace rimu
