// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Weight files (docs/fusion.md "Weight files", byte by byte and key by key):
//   json      canonical JSON, the master copy (schema docs/weights.schema.json)
//   c-header  static const float arrays for firmware plus RIMU_WEIGHTS_CRC32
//   blob      "RIMW" | u16 version | u16 boards | u8 sensors | 3 reserved |
//             float32 LE weights [sensor][board][axis] | CRC-32 (LE)
//   kalibr    Kalibr imu.yaml of the fused IMU, from the predicted fused noise
// Every writer validates the table first; every reader validates everything
// (structure, board count, finite positive weights summing to 1 per axis
// within 1e-6, CRC) and names the first problem in one line.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/Result.h"
#include "fusion/WeightTable.h"

namespace rimu::fusion {

enum class WeightFormat { Json, CHeader, Blob, Kalibr };
const char* formatName(WeightFormat f);  // "json", "c-header", "blob", "kalibr"
Result<WeightFormat> parseWeightFormat(const std::string& name);
struct CheckedFile;

inline constexpr int kWeightsSchemaVersion = 1;
inline constexpr uint16_t kBlobVersion = 1;
inline constexpr double kWeightSumTolerance = 1e-6;

// Structure, board count, ids, finite positive weights summing to 1 per axis
// within 1e-6, finite positive noise terms.
Status validate(const WeightTable& t);

// --- JSON -----------------------------------------------------------------
std::string toJson(const WeightTable& t);  // canonical: sorted keys, 2-space indent
Result<WeightTable> parseWeightsJson(const std::string& text);

// --- Blob -----------------------------------------------------------------
size_t blobSize(size_t boards);  // 16 + 36 * boards
Result<std::vector<uint8_t>> toBlob(const WeightTable& t);
// Weights only: ids b1..bN, no noise, method from nothing (inverse-variance).
Result<WeightTable> parseBlob(const uint8_t* data, size_t size);
// The CRC-32/ISO-HDLC the blob of `t` carries (= RIMU_WEIGHTS_CRC32 of its header).
Result<uint32_t> blobCrc(const WeightTable& t);

// --- C header -------------------------------------------------------------
Result<std::string> toCHeader(const WeightTable& t);
// A C99 float literal of f that reads back as f: shortest digits, always with
// a '.' or an exponent ("30.0f", never the invalid "30f"). Also for
// calib::toCHeader.
std::string cFloatLiteral(float f);
// Reads back a header written by toCHeader: the defines, the three arrays;
// the CRC is recomputed from the arrays' floats.
Result<WeightTable> parseCHeader(const std::string& text);

// --- Kalibr imu.yaml ------------------------------------------------------
struct KalibrImu {
  double accelerometer_noise_density = 0;  // m/s^2/sqrt(Hz)
  double accelerometer_random_walk = 0;    // m/s^3/sqrt(Hz)
  double gyroscope_noise_density = 0;      // rad/s/sqrt(Hz)
  double gyroscope_random_walk = 0;        // rad/s^2/sqrt(Hz)
  double update_rate = 0;                  // Hz
  std::string rostopic = "/imu0";
  bool operator==(const KalibrImu&) const = default;
};
// The fused IMU's noise predicted from the table (predictFused), the largest
// of the three body axes for each sensor (Kalibr has one value per sensor).
// rate_hz <= 0 takes the table's rate. Refused with the reason when an N or K
// is not determined or no rate is known.
Result<KalibrImu> kalibrFor(const WeightTable& t, double rate_hz = 0);
std::string toKalibrYaml(const KalibrImu& k, const std::string& comment = {});
Result<KalibrImu> parseKalibrYaml(const std::string& text);

// --- Any format -------------------------------------------------------------
struct CheckedFile {
  WeightFormat format = WeightFormat::Json;
  std::optional<WeightTable> table;  // json, c-header, blob
  std::optional<KalibrImu> kalibr;   // kalibr
  std::string summary;               // one line for `rimu check`
};
// Detects the format from the content ("RIMW" magic, '{', C preprocessor /
// comment, Kalibr keys) and validates it.
Result<CheckedFile> checkWeightFile(const std::string& bytes);
// A weight table from any of json, c-header, blob (what `rimu fuse --weights`
// reads); a Kalibr file is refused (it holds no weights).
Result<WeightTable> readWeightTable(const std::string& bytes);

// --- The codec table: one row per format, what every writer and reader uses --
// A new format is one row here and one file beside WeightFiles.cpp.
struct WeightEncodeOptions {
  double rate_hz = 0;   // kalibr update_rate [Hz]; <= 0: the table's rate
  std::string comment;  // kalibr: a comment line (provenance)
};
struct WeightCodec {
  WeightFormat format;
  const char* name;    // --format value: "json", "c-header", "blob", "kalibr"
  const char* suffix;  // file name suffix: ".json", ".h", ".bin", ".yaml"
  const char* title;   // "weights JSON", "C header", "RIMW blob", "Kalibr imu.yaml"
  bool binary;         // not for a terminal (stdout)
  bool (*detect)(const std::string& bytes);  // exclusive: at most one row says yes
  Result<std::string> (*encode)(const WeightTable& t, const WeightEncodeOptions& o);
  Result<CheckedFile> (*check)(const std::string& bytes);  // parse and validate
};
std::span<const WeightCodec> weightCodecs();  // in WeightFormat order
const WeightCodec& weightCodec(WeightFormat f);
// The table in format f; validated first, the Error prefixed with the format.
Result<std::string> encodeWeights(const WeightTable& t, WeightFormat f,
                                  const WeightEncodeOptions& o = {});

}  // namespace rimu::fusion
