// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Reads RIMU's own CSV table back: what `rimu decode --csv` and `rimu fuse
// --csv` write (formats/FrameTable.h), so every command reads every other
// command's output. Header `t_s,seq,` then channel names
// `<source>.<sensor>[.<axis>]`; values in SI; an empty field is NaN.
//   b<N>.*   -> one SensorFrame per row (fresh bits where a value is present)
//   imu.*    -> ImuSample per row; fused.* -> FusedSample per row
//   stim.*   -> StimSample, ahrs.* -> AhrsSample: these columns repeat the
//               latest reference sample, so a sample is emitted only when
//               its values differ from the previous row's, at that row's time
// Unknown columns are an error naming them (a table is ours; a foreign CSV
// goes to the generic CSV decoder). Bad rows are counted and skipped; more
// than 1 % of them is an error (csv::kMaxBadRowFraction), and so is t_s going
// backwards unless seq goes back too (a device restart in the recording).

#include <string>
#include <vector>

#include "formats/CsvDecoder.h"
#include "protocol/Frames.h"

namespace rimu::formats {

class TableDecoder : public Decoder {
 public:
  TableDecoder();
  void feed(const uint8_t* data, size_t n, FrameSink& sink) override;
  void finish(FrameSink& sink) override;
  // True when `header_line` is a RIMU table header.
  static bool looksLikeTable(std::string_view header_line);

 private:
  struct Column {
    enum Kind { Board, Stim, Ahrs, Imu, Fused } kind;
    int board = 0;  // Board: 0-based
    int field = 0;  // see TableDecoder.cpp
  };
  void line(std::string_view s, uint64_t number, bool overlong, bool terminated, FrameSink& sink);
  bool header(std::string_view s);
  void row(uint64_t number, bool terminated, FrameSink& sink);

  csv::LineSplitter lines_;
  csv::GapCounter gaps_;
  bool haveHeader_ = false;
  std::vector<Column> cols_;
  std::vector<std::string_view> fields_;
  std::vector<double> values_, prevStim_, prevAhrs_;
  int boards_ = 0;
  uint64_t prevLine_ = 0;
  uint32_t prevSeq_ = 0;
  bool havePrevSeq_ = false;
  bool hasStim_ = false, hasAhrs_ = false, hasImu_ = false, hasFused_ = false;
  bool stimDang_ = false, stimDvel_ = false;
};

}  // namespace rimu::formats
