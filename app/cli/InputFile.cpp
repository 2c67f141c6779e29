// SPDX-License-Identifier: GPL-3.0-or-later
#include "InputFile.h"

#include "calib/Calibration.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "record/AtomicFile.h"
#include "record/Manifest.h"

namespace rimu::cli {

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
  in.format_ = requested;
  if (in.format_ == formats::Format::Auto) {
    in.format_ = formats::detectFormat(in.buf_.data(), std::min<size_t>(in.n_, 64 << 10));
    if (in.format_ == formats::Format::Auto)
      return Error{who + in.path_ +
                   ": format not recognised (no RIMU packet, STIM300 datagram or CSV header "
                   "found in the first 64 KiB); name it with --format"};
  }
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
