// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/RecordingReader.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <thread>

#include "common/Files.h"
#include "protocol/RimuDecoder.h"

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
  in.options_ = opt;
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

namespace {
struct Discard final : FrameSink {};

DecodeStats sum(const DecodeStats& a, const DecodeStats& b) {
  DecodeStats s;
  s.frames = a.frames + b.frames;
  s.crc_errors = a.crc_errors + b.crc_errors;
  s.gaps = a.gaps + b.gaps;
  s.skipped_bytes = a.skipped_bytes + b.skipped_bytes;
  s.unknown_packets = a.unknown_packets + b.unknown_packets;
  s.truncated = a.truncated + b.truncated;
  s.lost_packets = a.lost_packets + b.lost_packets;
  s.malformed = a.malformed + b.malformed;
  s.held_dropped = a.held_dropped + b.held_dropped;
  s.invalid_samples = a.invalid_samples + b.invalid_samples;
  s.first_problem = a.first_problem.empty() ? b.first_problem : a.first_problem;
  return s;
}

// Feeds bytes [from, to) of `f` (to = UINT64_MAX: to the end) to `d`.
bool feedRange(std::FILE* f, uint64_t from, uint64_t to, std::vector<uint8_t>& buf, Decoder& d,
               FrameSink& sink) {
  if (fseeko(f, static_cast<off_t>(from), SEEK_SET) != 0) return false;
  for (uint64_t pos = from; pos < to;) {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(buf.size(), to - pos));
    const size_t k = std::fread(buf.data(), 1, want, f);
    if (k == 0) return to == UINT64_MAX && !std::ferror(f);
    d.feed(buf.data(), k, sink);
    if (!d.error().empty()) return true;
    pos += k;
  }
  return true;
}
}  // namespace

Result<bool> RecordingReader::decodeSplit(FrameSink& first, FrameSink& second, const Split& split) {
  auto* a = dynamic_cast<RimuDecoder*>(decoder_.get());
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path_, ec);
  auto serial = [&]() -> Result<bool> {
    if (auto st = decodeInto(first); !st) return st.error();
    return false;
  };
  if (!a || ec || size < split.min_bytes || size < 2) return serial();
  // The seam: just after the first delimiter at or past the middle.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> fb{std::fopen(path_.c_str(), "rb"), std::fclose};
  if (!fb) return serial();
  std::vector<uint8_t> bufB(1 << 20);
  uint64_t seam = 0;
  if (fseeko(fb.get(), static_cast<off_t>(size / 2), SEEK_SET) == 0) {
    const size_t k = std::fread(bufB.data(), 1, std::min<size_t>(64 << 10, bufB.size()), fb.get());
    if (const void* z = std::memchr(bufB.data(), 0, k))
      seam = size / 2 + uint64_t(static_cast<const uint8_t*>(z) - bufB.data()) + 1;
  }
  if (seam == 0 || seam >= size || seam <= buf_.size()) return serial();

  std::unique_ptr<Decoder> made = formats::makeDecoder(format_, options_);
  auto* b = dynamic_cast<RimuDecoder*>(made.get());
  if (!b) return serial();
  RimuDecoder::Carry atSeamB;
  bool okB = false;
  std::exception_ptr thrown;
  {
    std::jthread side([&] {
      try {
        Discard nothing;
        const uint64_t from = seam > split.prime_bytes ? seam - split.prime_bytes : 0;
        if (!feedRange(fb.get(), from, seam, bufB, *b, nothing)) return;
        atSeamB = b->carry();
        b->setStats({});
        if (!feedRange(fb.get(), seam, UINT64_MAX, bufB, *b, second)) return;
        b->finish(second);
        okB = true;
      } catch (...) {
        thrown = std::current_exception();
      }
    });
    // This thread: the bytes before the seam (the first n_ are in buf_).
    uint64_t pos = 0;
    while (n_ > 0 && pos < seam) {
      const size_t take = static_cast<size_t>(std::min<uint64_t>(n_, seam - pos));
      a->feed(buf_.data(), take, first);
      pos += take;
      if (pos == seam) break;
      n_ = std::fread(buf_.data(), 1, buf_.size(), file_.get());
    }
  }  // joins the side thread
  if (thrown) std::rethrow_exception(thrown);
  if (std::ferror(file_.get()) || (!okB && std::ferror(fb.get())))
    return Error{"cannot read " + path_ + ": " + std::strerror(errno)};
  if (okB && a->error().empty() && b->error().empty() && a->carry() == atSeamB) {
    b->setStats(sum(a->stats(), b->stats()));
    decoder_ = std::move(made);
    return true;
  }
  // The seam did not hold: the first decoder goes on from it.
  if (!feedRange(file_.get(), seam, UINT64_MAX, buf_, *a, first))
    return Error{"cannot read " + path_ + ": " + std::strerror(errno)};
  a->finish(first);
  if (!a->error().empty()) return Error{path_ + ": " + a->error()};
  return false;
}

}  // namespace rimu::record
