// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes every weight-file reader (JSON, C header, RIMW blob, Kalibr, the
// auto-detecting check), the mounting file and the Allan JSON reader: any
// input gives a value or one Error line, never a crash. An accepted table
// round-trips exactly through JSON, and the C99 firmware blob reader accepts
// exactly the blobs the C++ reader accepts.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fusion/Mounting.h"
#include "fusion/WeightFiles.h"
#include "fusion/WeightTable.h"
#include "protocol/rimu_protocol.h"

namespace {
template <class T>
void checkError(const rimu::Result<T>& r) {
  if (!r && (r.error().message.empty() || r.error().message.find('\n') != std::string::npos))
    std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rimu::fusion;
  const std::string text(reinterpret_cast<const char*>(data), size);

  auto blob = parseBlob(data, size);
  checkError(blob);
  rimu_weights w;
  const int cs = rimu_weights_parse(data, size, &w);
  if (blob.ok() != (cs == RIMU_WBLOB_OK)) std::abort();
  if (blob) {
    auto again = toBlob(*blob);
    if (!again || std::string(again->begin(), again->end()) != text) std::abort();
  }

  auto json = parseWeightsJson(text);
  checkError(json);
  if (json) {
    const std::string j = toJson(*json);
    auto back = parseWeightsJson(j);
    if (!back || !(*back == *json) || toJson(*back) != j) std::abort();
    if (!toBlob(*json) || !toCHeader(*json)) std::abort();
  }

  auto header = parseCHeader(text);
  checkError(header);
  if (header) {
    auto h = toCHeader(*header);
    if (!h || !parseCHeader(*h)) std::abort();
  }

  auto kalibr = parseKalibrYaml(text);
  checkError(kalibr);
  if (kalibr) {
    auto back = parseKalibrYaml(toKalibrYaml(*kalibr));
    if (!back || !(*back == *kalibr)) std::abort();
  }

  checkError(checkWeightFile(text));

  auto mounting = Mounting::parse(text);
  checkError(mounting);
  if (mounting) {
    auto back = Mounting::parse(mounting->toJson());
    if (!back || back->toJson() != mounting->toJson()) std::abort();
  }

  auto noise = parseAllanJson(text, "fuzz.json");
  checkError(noise);
  if (noise)
    for (Method m : {Method::Paper, Method::InverseVariance, Method::Equal}) {
      auto t =
          computeWeights(*noise, Mounting::defaultCube(static_cast<int>(noise->boards.size())), m);
      checkError(t);
      if (t && !validate(*t)) std::abort();
    }
  return 0;
}
