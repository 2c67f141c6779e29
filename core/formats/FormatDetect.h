// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Which decoder reads a file: by name (--format) or by looking at its first
// bytes (auto). One table of the input formats: a new format is one row in
// FormatDetect.cpp (and its detection in detectFormat), nothing else.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/Result.h"
#include "formats/CsvDecoder.h"
#include "protocol/Frames.h"
#include "protocol/Stim300.h"

namespace rimu::formats {

enum class Format { Auto, Rimu, Stim300, StDatalog, Csv, Table };

struct DecoderOptions;
struct InputFormat {
  Format format;
  const char* name;  // --format value: auto, rimu, stim300, st-datalog, csv, rimu-csv
  const char* note;  // shown after the name in the --format help, or ""
  bool text;         // a text format: a header line, then data lines
  std::unique_ptr<Decoder> (*make)(const DecoderOptions& opt);  // nullptr for auto
};
std::span<const InputFormat> inputFormats();  // in Format order

// auto|rimu|stim300|st-datalog|csv|rimu-csv (rimu-csv: RIMU's own CSV table,
// formats/TableDecoder.h)
Result<Format> parseFormat(const std::string& name);
const std::vector<std::string>& formatChoices();  // for --format
// "input format: auto (default), rimu, ..." for every command's --format help.
std::string formatHelp();
std::string formatName(Format f);

// Looks at the first bytes of a file (64 KiB is plenty). Text files are
// st-datalog when the header is the DataLog one, rimu-csv when it is RIMU's
// own table (t_s,seq,b1.gyr.x,...), csv otherwise; binary files
// are whichever of rimu / stim300 finds more valid packets. Auto = unknown.
Format detectFormat(const uint8_t* p, size_t n);

// The format of an input whose first bytes are head[0..n): `requested`
// when it is not Auto, else detectFormat(). The Error (nothing recognised)
// names what was tried, for the CLI and the station's replay alike:
// "format not recognised (not text; no valid RIMU packet - COBS frame with
// CRC-32 - and no STIM300 datagram with its CRC in the first 64 KiB)".
Result<Format> identifyFormat(const uint8_t* head, size_t n, Format requested);
// The bytes a text format needs before any data line (its header line,
// with the line end): empty for binary formats or when none is found.
size_t textHeaderLength(Format f, const uint8_t* head, size_t n);
bool isTextFormat(Format f);

struct DecoderOptions {
  stim300::Config stim300;  // for raw STIM300 streams without a config datagram
  CsvOptions csv;
};
std::unique_ptr<Decoder> makeDecoder(Format f, const DecoderOptions& opt);

}  // namespace rimu::formats
