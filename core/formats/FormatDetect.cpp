// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/FormatDetect.h"

#include <algorithm>
#include <cstring>

#include "formats/StDatalogDecoder.h"
#include "formats/TableDecoder.h"
#include "protocol/RimuDecoder.h"

namespace rimu::formats {
namespace {
struct CountingSink final : FrameSink {
  uint64_t n = 0;
  void onDeviceInfo(const DeviceInfo&) override { ++n; }
  void onSensorFrame(const SensorFrame&) override { ++n; }
  void onStimSample(const StimSample&) override { ++n; }
  void onAhrsSample(const AhrsSample&) override { ++n; }
  void onAck(const Ack&) override { ++n; }
  void onEvent(const DeviceEvent&) override { ++n; }
};
uint64_t validPackets(Decoder& d, const uint8_t* p, size_t n) {
  CountingSink s;
  d.feed(p, n, s);
  d.finish(s);
  return s.n + d.stats().held_dropped;  // held: valid packets waiting for DEVICE_INFO
}
}  // namespace

Result<Format> parseFormat(const std::string& name) {
  if (name == "auto") return Format::Auto;
  if (name == "rimu") return Format::Rimu;
  if (name == "stim300") return Format::Stim300;
  if (name == "st-datalog") return Format::StDatalog;
  if (name == "csv") return Format::Csv;
  if (name == "rimu-csv") return Format::Table;
  return Error{"unknown format '" + name +
               "' (expected auto, rimu, stim300, st-datalog, csv or rimu-csv)"};
}

const std::vector<std::string>& formatChoices() {
  static const std::vector<std::string> v = {"auto",       "rimu", "stim300",
                                             "st-datalog", "csv",  "rimu-csv"};
  return v;
}

std::string formatName(Format f) {
  switch (f) {
    case Format::Rimu:
      return "rimu";
    case Format::Stim300:
      return "stim300";
    case Format::StDatalog:
      return "st-datalog";
    case Format::Csv:
      return "csv";
    case Format::Table:
      return "rimu-csv";
    case Format::Auto:
      break;
  }
  return "auto";
}

Format detectFormat(const uint8_t* p, size_t n) {
  if (n == 0) return Format::Auto;
  size_t text = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t c = p[i];
    if (c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c != 0x7F)) ++text;
  }
  if (text == n) {
    size_t off = (n >= 3 && p[0] == 0xEF && p[1] == 0xBB && p[2] == 0xBF) ? 3 : 0;
    const char* s = reinterpret_cast<const char*>(p + off);
    const size_t m = n - off;
    auto starts = [&](const char* prefix) {
      const size_t k = std::strlen(prefix);
      return m >= k && std::memcmp(s, prefix, k) == 0;
    };
    if (starts("T [ms],AccX") || starts("hh:mm:ss ,AccX") || starts("hh:mm:ss,AccX"))
      return Format::StDatalog;
    const char* nl = static_cast<const char*>(std::memchr(s, '\n', m));
    if (TableDecoder::looksLikeTable(std::string_view(s, nl ? size_t(nl - s) : m)))
      return Format::Table;
    return Format::Csv;
  }
  RimuDecoder rimu;
  stim300::Stim300Decoder stim;
  const uint64_t a = validPackets(rimu, p, n);
  const uint64_t b = validPackets(stim, p, n);
  if (a == 0 && b == 0) return Format::Auto;
  return a >= b ? Format::Rimu : Format::Stim300;
}

Result<Format> identifyFormat(const uint8_t* head, size_t n, Format requested) {
  if (requested != Format::Auto) return requested;
  if (n == 0) return Error{"empty (no byte to recognise a format by)"};
  const Format f = detectFormat(head, std::min<size_t>(n, 64 << 10));
  if (f != Format::Auto) return f;
  return Error{"format not recognised (not text; no valid RIMU packet - COBS frame with "
               "CRC-32 - and no STIM300 datagram with its CRC in the first 64 KiB); name it "
               "with --format"};
}

bool isTextFormat(Format f) {
  return f == Format::Csv || f == Format::StDatalog || f == Format::Table;
}

size_t textHeaderLength(Format f, const uint8_t* head, size_t n) {
  if (!isTextFormat(f)) return 0;
  const auto* nl = static_cast<const uint8_t*>(std::memchr(head, '\n', n));
  return nl ? size_t(nl - head) + 1 : 0;
}

std::unique_ptr<Decoder> makeDecoder(Format f, const DecoderOptions& opt) {
  switch (f) {
    case Format::Rimu:
      return std::make_unique<RimuDecoder>();
    case Format::Stim300:
      return std::make_unique<stim300::Stim300Decoder>(opt.stim300);
    case Format::StDatalog:
      return std::make_unique<StDatalogDecoder>();
    case Format::Csv:
      return std::make_unique<CsvDecoder>(opt.csv);
    case Format::Table:
      return std::make_unique<TableDecoder>();
    case Format::Auto:
      break;
  }
  return nullptr;
}

}  // namespace rimu::formats
