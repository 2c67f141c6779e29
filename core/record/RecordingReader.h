// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Opening a recording, for every reader of one (the CLI's INPUT, the
// catalog's import scan, the station's replay): the path resolved (a file; a
// session directory, whose manifest.json is checked and names the stream,
// docs/recording.md; or a directory holding exactly one .rimu recording), its
// format named or detected from the first 64 KiB (formats/FormatDetect.h),
// its decoder made, and the bytes streamed through it in 1 MiB reads.
// Errors are one line naming the file.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/Result.h"
#include "formats/FormatDetect.h"
#include "protocol/Frames.h"
#include "record/Manifest.h"

namespace rimu::record {

struct RecordingPath {
  std::string stream;  // the file that holds the bytes
  bool session = false;  // came from a session directory's manifest
  // The session's flight annotations (manifest events of kind "annotation"),
  // in their order, as they stand (later annotation-edit / annotation-delete
  // events applied); empty for plain files.
  std::vector<SessionEvent> annotations;
  // The session's link gaps (manifest "gaps", docs/recording.md); empty for plain files.
  std::vector<Gap> gaps;
};
Result<RecordingPath> resolveRecording(const std::string& path);

class RecordingReader {
 public:
  static Result<RecordingReader> open(const std::string& path, formats::Format requested,
                                      const formats::DecoderOptions& opt);
  // Feeds the whole input to the decoder and finishes it.
  Status decodeInto(FrameSink& sink);

  // decodeInto on two threads, for a RIMU stream of at least `min_bytes`:
  // the bytes up to the first packet delimiter past the middle (the seam)
  // go to `first` on the calling thread; the rest go to `second` on another
  // thread, through a second decoder that has first decoded the
  // `prime_bytes` before the seam with nothing kept, so that it reaches the
  // seam in the state the first decoder ends in there. That is checked
  // (RimuDecoder::Carry: the last DEVICE_INFO, the sequence counter, the
  // STIM300 decoder's state ...): when the two differ, the first decoder
  // goes on over the rest into `first` and `second` must be dropped.
  // Returns whether `second` holds the rest. Either way `first` followed by
  // `second` is what decodeInto gives, and decoder().stats() are its counters.
  struct Split {
    uint64_t min_bytes = uint64_t{8} << 20;
    uint64_t prime_bytes = uint64_t{4} << 20;  // some 130 s of the reference cube's stream
  };
  Result<bool> decodeSplit(FrameSink& first, FrameSink& second, const Split& split);
  Result<bool> decodeSplit(FrameSink& first, FrameSink& second) {
    return decodeSplit(first, second, Split{});
  }
  const std::string& path() const { return path_; }  // the stream's file
  formats::Format format() const { return format_; }
  Decoder& decoder() { return *decoder_; }
  const std::vector<SessionEvent>& annotations() const { return annotations_; }
  const std::vector<Gap>& gaps() const { return gaps_; }  // a session's link gaps

 private:
  RecordingReader() = default;
  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, std::fclose};
  std::vector<uint8_t> buf_;
  size_t n_ = 0;
  formats::Format format_ = formats::Format::Auto;
  formats::DecoderOptions options_;
  std::unique_ptr<Decoder> decoder_;
  std::vector<SessionEvent> annotations_;
  std::vector<Gap> gaps_;
};

}  // namespace rimu::record
