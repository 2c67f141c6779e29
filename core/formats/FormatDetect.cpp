// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/FormatDetect.h"

#include <algorithm>
#include <cstring>

#include "common/Text.h"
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

namespace {

std::unique_ptr<Decoder> makeRimu(const DecoderOptions&) { return std::make_unique<RimuDecoder>(); }
std::unique_ptr<Decoder> makeStim300(const DecoderOptions& o) {
  return std::make_unique<stim300::Stim300Decoder>(o.stim300);
}
std::unique_ptr<Decoder> makeStDatalog(const DecoderOptions&) {
  return std::make_unique<StDatalogDecoder>();
}
std::unique_ptr<Decoder> makeCsv(const DecoderOptions& o) {
  return std::make_unique<CsvDecoder>(o.csv);
}
std::unique_ptr<Decoder> makeTable(const DecoderOptions&) {
  return std::make_unique<TableDecoder>();
}

const InputFormat kFormats[] = {
    {Format::Auto, "auto", "(default)", false, nullptr},
    {Format::Rimu, "rimu", "", false, makeRimu},
    {Format::Stim300, "stim300", "", false, makeStim300},
    {Format::StDatalog, "st-datalog", "", true, makeStDatalog},
    {Format::Csv, "csv", "", true, makeCsv},
    {Format::Table, "rimu-csv", "(RIMU's own CSV)", true, makeTable},
};

const InputFormat& row(Format f) {
  for (const InputFormat& r : kFormats)
    if (r.format == f) return r;
  return kFormats[0];  // unreachable: every enumerator has its row
}

}  // namespace

std::span<const InputFormat> inputFormats() { return kFormats; }

const std::vector<std::string>& formatChoices() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> names;
    for (const InputFormat& r : kFormats) names.emplace_back(r.name);
    return names;
  }();
  return v;
}

Result<Format> parseFormat(const std::string& name) {
  for (const InputFormat& r : kFormats)
    if (name == r.name) return r.format;
  return Error{"unknown format '" + name + "' (expected " + listWithOr(formatChoices()) + ")"};
}

std::string formatHelp() {
  std::string h = "input format:";
  for (const InputFormat& r : kFormats) {
    h += &r == &kFormats[0] ? " " : ", ";
    h += r.name;
    if (*r.note) h += std::string(" ") + r.note;
  }
  return h;
}

std::string formatName(Format f) { return row(f).name; }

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

bool isTextFormat(Format f) { return row(f).text; }

size_t textHeaderLength(Format f, const uint8_t* head, size_t n) {
  if (!isTextFormat(f)) return 0;
  const auto* nl = static_cast<const uint8_t*>(std::memchr(head, '\n', n));
  return nl ? size_t(nl - head) + 1 : 0;
}

std::unique_ptr<Decoder> makeDecoder(Format f, const DecoderOptions& opt) {
  const InputFormat& r = row(f);
  return r.make ? r.make(opt) : nullptr;
}

}  // namespace rimu::formats
