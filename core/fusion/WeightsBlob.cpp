// SPDX-License-Identifier: GPL-3.0-or-later
// Weight files, the RIMW blob (docs/fusion.md "Weight files"): the compact
// little-endian form the firmware receives by UPLOAD_WEIGHTS.
#include "fusion/WeightFiles.h"

#include <cstring>
#include <limits>
#include <vector>

#include "fusion/WeightFilesDetail.h"
#include "protocol/Crc32.h"

namespace rimu::fusion {

using namespace detail;

namespace {

constexpr size_t kBlobHeader = 12;  // magic 4, version 2, boards 2, sensors 1, reserved 3
constexpr size_t kBlobCrc = 4;

uint16_t getU16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t getU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

void putU16(std::vector<uint8_t>& b, uint16_t v) {
  b.push_back(static_cast<uint8_t>(v));
  b.push_back(static_cast<uint8_t>(v >> 8));
}

void putU32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

}  // namespace

size_t blobSize(size_t boards) { return kBlobHeader + boards * 3 * 3 * 4 + kBlobCrc; }

Result<std::vector<uint8_t>> toBlob(const WeightTable& t) {
  if (auto v = validate(t); !v) return Error{"blob: " + v.error().message};
  const size_t n = t.boards();
  std::vector<uint8_t> b;
  b.reserve(blobSize(n));
  for (char c : {'R', 'I', 'M', 'W'}) b.push_back(static_cast<uint8_t>(c));
  putU16(b, kBlobVersion);
  putU16(b, static_cast<uint16_t>(n));
  b.push_back(static_cast<uint8_t>(kSensors));
  for (int i = 0; i < 3; ++i) b.push_back(0);
  for (int s = 0; s < kSensors; ++s)
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const float f =
            static_cast<float>(t.weights[static_cast<size_t>(s)][i][static_cast<size_t>(k)]);
        uint32_t u;
        std::memcpy(&u, &f, 4);
        putU32(b, u);
      }
  putU32(b, crc32(b.data(), b.size()));
  return b;
}

Result<uint32_t> blobCrc(const WeightTable& t) {
  auto b = toBlob(t);
  if (!b) return b.error();
  return getU32(b->data() + b->size() - kBlobCrc);
}

Result<WeightTable> parseBlob(const uint8_t* p, size_t size) {
  const std::string e = "blob: ";
  if (size < blobSize(1))
    return Error{e + std::to_string(size) + " bytes, shorter than the smallest blob (" +
                 std::to_string(blobSize(1)) + " bytes: 16 + 36 per board)"};
  if (std::memcmp(p, "RIMW", 4) != 0) return Error{e + "bytes 0-3: expected the magic \"RIMW\""};
  if (const uint16_t v = getU16(p + 4); v != kBlobVersion)
    return Error{e + "bytes 4-5: version " + std::to_string(v) + ", expected " +
                 std::to_string(kBlobVersion)};
  const size_t n = getU16(p + 6);
  if (n < 1 || n > static_cast<size_t>(kMaxBoards))
    return Error{e + "bytes 6-7: board count " + std::to_string(n) + ", expected 1.." +
                 std::to_string(kMaxBoards)};
  if (p[8] != kSensors)
    return Error{e + "byte 8: sensor count " + std::to_string(p[8]) +
                 ", expected 3 (gyr, acc, mag)"};
  if (p[9] != 0 || p[10] != 0 || p[11] != 0) return Error{e + "bytes 9-11: reserved, expected 0"};
  if (size != blobSize(n))
    return Error{e + std::to_string(size) + " bytes, expected " + std::to_string(blobSize(n)) +
                 " for " + std::to_string(n) + " boards"};
  const uint32_t stored = getU32(p + size - kBlobCrc), computed = crc32(p, size - kBlobCrc);
  if (stored != computed)
    return Error{e + "CRC-32 " + hex32(stored) + " in bytes " + std::to_string(size - kBlobCrc) +
                 "-" + std::to_string(size - 1) + " does not match the content (" +
                 hex32(computed) + "): the blob is damaged"};
  WeightTable t = weightsOnly(n, "RIMW blob");
  size_t off = kBlobHeader;
  for (int s = 0; s < kSensors; ++s)
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k, off += 4) {
        const uint32_t u = getU32(p + off);
        float f;
        std::memcpy(&f, &u, 4);
        // +0 is an excluded board (all its weights are; validate() checks).
        if (u != 0 &&
            (!finitePositive(static_cast<double>(f)) || f < std::numeric_limits<float>::min()))
          return Error{e + sensorName(static_cast<Sensor>(s)) + " weight [board " +
                       std::to_string(i) + "][axis " + kAxisNames[k] + "] at byte " +
                       std::to_string(off) +
                       ": expected a finite positive normal float32 (or 0 for an excluded "
                       "board), got " +
                       fmt(static_cast<double>(f))};
        t.weights[static_cast<size_t>(s)][i][static_cast<size_t>(k)] = static_cast<double>(f);
      }
  excludedFromZeros(t);
  if (auto v = validate(t); !v) return Error{e + v.error().message};
  return t;
}

}  // namespace rimu::fusion
