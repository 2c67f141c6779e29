// SPDX-License-Identifier: GPL-3.0-or-later
#include "InputFile.h"

#include "calib/Calibration.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "record/AtomicFile.h"
#include "record/Manifest.h"

namespace rimu::cli {

std::vector<OptionSpec> withInputOptions(std::vector<OptionSpec> own,
                                         const std::string& rateHelp) {
  own.push_back({"--format", "F",
                 "input format: auto (default), rimu, stim300, st-datalog, csv, rimu-csv (RIMU's "
                 "own CSV)"});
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
  namespace fs = std::filesystem;
  const std::string who = "rimu " + command + ": ";
  std::error_code ec;
  fs::path p(arg);
  std::vector<record::SessionEvent> notes;
  if (!fs::exists(p, ec)) return Error{who + arg + ": no such file or directory"};
  if (fs::is_directory(p, ec) && fs::exists(p / record::kManifestName, ec)) {
    // A session directory (docs/recording.md): its manifest names the stream.
    const std::string mpath = (p / record::kManifestName).string();
    auto text = record::readWholeFile(mpath, 16u << 20);
    if (!text) return Error{who + text.error().message};
    auto m = record::parseManifest(*text, mpath);
    if (!m)
      return Error{who + m.error().message + "; to read the recording anyway, name " +
                   (p / record::kStreamName).string() + " itself"};
    for (const auto& n : record::currentNotes(*m)) notes.push_back(n.note);  // edits applied
    p /= m->stream;
    if (!fs::exists(p, ec))
      return Error{who + mpath + " names " + m->stream + ", which is not in " + arg};
  } else if (fs::is_directory(p, ec)) {
    // A directory holding one recording; accept it wherever a file is.
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(p, ec))
      if (e.is_regular_file() && e.path().extension() == ".rimu") found.push_back(e.path());
    if (found.size() != 1)
      return Error{who + arg + ": a directory must hold exactly one .rimu recording (found " +
                   std::to_string(found.size()) + ")"};
    p = found.front();
  }
  InputFile in;
  in.annotations_ = std::move(notes);
  in.command_ = command;
  in.path_ = p.string();
  in.file_.reset(std::fopen(in.path_.c_str(), "rb"));
  if (!in.file_) return Error{who + "cannot open " + in.path_ + ": " + std::strerror(errno)};
  in.buf_.resize(1 << 20);
  in.n_ = std::fread(in.buf_.data(), 1, in.buf_.size(), in.file_.get());
  if (std::ferror(in.file_.get()))
    return Error{who + "cannot read " + in.path_ + ": " + std::strerror(errno)};
  if (in.n_ == 0) return Error{who + in.path_ + " is empty"};
  auto fmt = formats::identifyFormat(in.buf_.data(), in.n_, requested);
  if (!fmt) return Error{who + in.path_ + ": " + fmt.error().message};
  in.format_ = *fmt;
  in.decoder_ = formats::makeDecoder(in.format_, opt);
  return in;
}

Status InputFile::decodeInto(FrameSink& sink) {
  const std::string who = "rimu " + command_ + ": ";
  while (n_ > 0) {
    decoder_->feed(buf_.data(), n_, sink);
    if (!decoder_->error().empty()) break;
    n_ = std::fread(buf_.data(), 1, buf_.size(), file_.get());
  }
  if (std::ferror(file_.get()))
    return Error{who + "cannot read " + path_ + ": " + std::strerror(errno)};
  decoder_->finish(sink);
  // A calibration with latencies holds frames back (docs/calibration.md): let them out.
  if (auto* applier = dynamic_cast<calib::Applier*>(&sink)) applier->finish();
  if (!decoder_->error().empty()) return Error{who + path_ + ": " + decoder_->error()};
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
