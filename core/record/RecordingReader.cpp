// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/RecordingReader.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "common/Files.h"

namespace rimu::record {

Result<RecordingPath> resolveRecording(const std::string& arg) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p(arg);
  RecordingPath r;
  if (!fs::exists(p, ec)) return Error{arg + ": no such file or directory"};
  if (fs::is_directory(p, ec) && fs::exists(p / kManifestName, ec)) {
    // A session directory (docs/recording.md): its manifest names the stream.
    const std::string mpath = (p / kManifestName).string();
    auto text = readWholeFile(mpath, 16u << 20);
    if (!text) return text.error();
    auto m = parseManifest(*text, mpath);
    if (!m)
      return Error{m.error().message + "; to read the recording anyway, name " +
                   (p / kStreamName).string() + " itself"};
    for (const auto& n : currentNotes(*m)) r.annotations.push_back(n.note);  // edits applied
    r.gaps = m->gaps;
    p /= m->stream;
    if (!fs::exists(p, ec)) return Error{mpath + " names " + m->stream + ", which is not in " + arg};
    r.session = true;
  } else if (fs::is_directory(p, ec)) {
    // A directory holding one recording; accept it wherever a file is.
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(p, ec))
      if (e.is_regular_file() && e.path().extension() == ".rimu") found.push_back(e.path());
    if (found.size() != 1)
      return Error{arg + ": a directory must hold exactly one .rimu recording (found " +
                   std::to_string(found.size()) + ")"};
    p = found.front();
  }
  r.stream = p.string();
  return r;
}

Result<RecordingReader> RecordingReader::open(const std::string& arg, formats::Format requested,
                                              const formats::DecoderOptions& opt) {
  auto where = resolveRecording(arg);
  if (!where) return where.error();
  RecordingReader in;
  in.annotations_ = std::move(where->annotations);
  in.gaps_ = std::move(where->gaps);
  in.path_ = where->stream;
  in.file_.reset(std::fopen(in.path_.c_str(), "rb"));
  if (!in.file_) return Error{"cannot open " + in.path_ + ": " + std::strerror(errno)};
  in.buf_.resize(1 << 20);
  in.n_ = std::fread(in.buf_.data(), 1, in.buf_.size(), in.file_.get());
  if (std::ferror(in.file_.get()))
    return Error{"cannot read " + in.path_ + ": " + std::strerror(errno)};
  if (in.n_ == 0) return Error{in.path_ + " is empty"};
  auto fmt = formats::identifyFormat(in.buf_.data(), in.n_, requested);
  if (!fmt) return Error{in.path_ + ": " + fmt.error().message};
  in.format_ = *fmt;
  in.decoder_ = formats::makeDecoder(in.format_, opt);
  return in;
}

Status RecordingReader::decodeInto(FrameSink& sink) {
  while (n_ > 0) {
    decoder_->feed(buf_.data(), n_, sink);
    if (!decoder_->error().empty()) break;
    n_ = std::fread(buf_.data(), 1, buf_.size(), file_.get());
  }
  if (std::ferror(file_.get())) return Error{"cannot read " + path_ + ": " + std::strerror(errno)};
  decoder_->finish(sink);
  if (!decoder_->error().empty()) return Error{path_ + ": " + decoder_->error()};
  return okStatus();
}

}  // namespace rimu::record
