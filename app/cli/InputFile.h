// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The INPUT of every command that reads data (decode, allan, fuse,
// characterize, ...): record::RecordingReader (a file, a session directory or
// a directory holding one .rimu recording, its format named or detected),
// with the command's input options. Errors are one line, prefixed
// "rimu <command>: ".

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "Args.h"
#include "common/Result.h"
#include "formats/FormatDetect.h"
#include "record/Manifest.h"
#include "record/RecordingReader.h"

namespace rimu::cli {

// The input options of every command that reads a recording (decode, allan,
// fuse, attitude, characterize --input, magcal, calibrate, export-hdf5,
// compare --stim), declared here once:
//   --format F  --stim300-acc-range G  --csv-columns MAP  --csv-units UNITS  --rate HZ
// A command appends them to its own:  kSpecs = withInputOptions({...});
// `rateHelp` replaces the help of --rate where the command gives it more
// meaning (allan, export-hdf5: also the grid rate of every source).
std::vector<OptionSpec> withInputOptions(std::vector<OptionSpec> own,
                                         const std::string& rateHelp = "");
struct InputOptions {
  formats::Format format = formats::Format::Auto;
  formats::DecoderOptions decoder;
  double rate_hz = 0;  // --rate; 0 when not given
};
// The parsed options; an Error (exit code 2) starts with "rimu <command>: ".
Result<InputOptions> inputOptions(const std::string& command, const Args& args);

class InputFile {
 public:
  static Result<InputFile> open(const std::string& command, const std::string& arg,
                                formats::Format requested, const formats::DecoderOptions& opt);
  static Result<InputFile> open(const std::string& command, const std::string& arg,
                                const InputOptions& opt) {
    return open(command, arg, opt.format, opt.decoder);
  }
  // Feeds the whole input to the decoder and finishes it.
  Status decodeInto(FrameSink& sink);
  const std::string& path() const { return reader_->path(); }
  formats::Format format() const { return reader_->format(); }
  Decoder& decoder() { return reader_->decoder(); }
  // A session directory's flight annotations (record/RecordingReader.h).
  const std::vector<record::SessionEvent>& annotations() const { return reader_->annotations(); }

 private:
  InputFile() = default;
  std::string command_;
  std::unique_ptr<record::RecordingReader> reader_;
};

// An output named on the command line: a file, or "-" for stdout; buffered
// in 1 MiB. nullptr from get() when no path was given.
class OutputFile {
 public:
  static Result<OutputFile> open(const std::string& command,
                                 const std::optional<std::string>& path);
  std::FILE* get() const { return out_; }
  bool isStdout() const { return out_ == stdout; }

 private:
  OutputFile() = default;
  std::FILE* out_ = nullptr;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> owned_{nullptr, std::fclose};
};

}  // namespace rimu::cli
