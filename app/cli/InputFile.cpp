// SPDX-License-Identifier: GPL-3.0-or-later
#include "InputFile.h"

#include "calib/Calibration.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "common/Files.h"
#include "record/Manifest.h"

namespace rimu::cli {

std::vector<OptionSpec> withInputOptions(std::vector<OptionSpec> own,
                                         const std::string& rateHelp) {
  own.push_back({"--format", "F", formats::formatHelp()});
  own.push_back({"--stim300-acc-range", "G",
                 "STIM300 accelerometer range in g (5, 10, 30, 80; default 10) when a raw "
                 "STIM300 stream has no configuration datagram"});
  own.push_back({"--csv-columns", "MAP",
                 "generic CSV: field=column pairs, e.g. t_s=time,gyr_x=wx (fields t_s, gyr_x..z, "
                 "acc_x..z, mag_x..z, temp)"});
  own.push_back({"--csv-units", "UNITS",
                 "generic CSV: group=unit pairs, e.g. time=ms,gyr=deg/s,acc=g,mag=uT (default SI)"});
  own.push_back({"--rate", "HZ",
                 rateHelp.empty() ? "generic CSV without a time column: sample rate in Hz"
                                  : rateHelp});
  return own;
}

Result<InputOptions> inputOptions(const std::string& command, const Args& args) {
  const std::string who = "rimu " + command + ": ";
  InputOptions o;
  auto name = args.choice("--format", "auto", formats::formatChoices());
  if (!name) return name.error();
  o.format = *formats::parseFormat(*name);
  auto range = args.integer("--stim300-acc-range", 10, 5, 80);
  if (!range) return range.error();
  if (*range != 5 && *range != 10 && *range != 30 && *range != 80)
    return Error{who + "--stim300-acc-range must be 5, 10, 30 or 80 (g)"};
  o.decoder.stim300.acc_range_g = int(*range);
  auto rate = args.number("--rate", 0, 0, 1e7);
  if (!rate) return rate.error();
  o.rate_hz = *rate;
  auto csv = CsvDecoder::makeOptions(args.get("--csv-columns").value_or(""),
                                     args.get("--csv-units").value_or(""), o.rate_hz);
  if (!csv) return Error{who + csv.error().message};
  o.decoder.csv = *csv;
  return o;
}

Result<InputFile> InputFile::open(const std::string& command, const std::string& arg,
                                  formats::Format requested, const formats::DecoderOptions& opt) {
  auto r = record::RecordingReader::open(arg, requested, opt);
  if (!r) return Error{"rimu " + command + ": " + r.error().message};
  InputFile in;
  in.command_ = command;
  in.reader_ = std::make_unique<record::RecordingReader>(std::move(*r));
  return in;
}

Status InputFile::decodeInto(FrameSink& sink) {
  Status st = reader_->decodeInto(sink);
  // A calibration with latencies holds frames back (docs/calibration.md): let them out.
  if (auto* applier = dynamic_cast<calib::Applier*>(&sink)) applier->finish();
  if (!st) return Error{"rimu " + command_ + ": " + st.error().message};
  return okStatus();
}

Result<OutputFile> OutputFile::open(const std::string& command,
                                    const std::optional<std::string>& path) {
  OutputFile o;
  if (!path) return o;
  if (*path == "-") {
    o.out_ = stdout;
  } else {
    o.owned_.reset(std::fopen(path->c_str(), "wb"));
    if (!o.owned_)
      return Error{"rimu " + command + ": cannot create " + *path + ": " + std::strerror(errno)};
    o.out_ = o.owned_.get();
  }
  std::setvbuf(o.out_, nullptr, _IOFBF, 1 << 20);
  return o;
}

}  // namespace rimu::cli
