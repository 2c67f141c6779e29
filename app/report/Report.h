// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// PDF characterization report of a session or a batch (docs/reports.md),
// drawn with QPainter on a QPdfWriter (A4, 300 dpi). Needs a
// QGuiApplication (the offscreen platform does when there is no display).
// Pages: a summary (what, when, temperatures, pass/fail per board against the
// thresholds), one page per board (Allan deviation plots of the gyroscope and
// accelerometer axes with the confidence band, the slope lines of the
// read-outs -1, -1/2, 0, +1/2, +1 and their read-out points, the parameter
// table with intervals, units and pass/fail), the weight table when there is
// one, the temperature history when there is one.
#include <QString>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "record/AllanJsonReader.h"
#include "record/RecordingScan.h"
#include "common/Result.h"
#include "fusion/WeightTable.h"

namespace rimu::report {

// Upper limits per sensor ("gyr", "acc") and term, in display units
// (core/allan/NoiseParams.h). A determined parameter passes when its value is
// at or below the limit; a term without a limit is not judged.
struct Thresholds {
  std::map<std::pair<std::string, allan::Term>, double> max_display;
  std::string source;  // shown in the report
  std::optional<double> limit(const std::string& sensor, allan::Term t) const;
};
// LSM6DSM datasheet (ST DocID028165, Table 3, high-performance mode, typical):
// gyroscope rate noise density 3.8 mdps/sqrt(Hz) -> N 0.228 deg/sqrt(h);
// accelerometer noise density 90 ug/sqrt(Hz) at +-2 g -> N 0.0530 m/s/sqrt(h).
// The datasheet gives no bias instability, so B is not judged by default.
Thresholds defaultThresholds();
// {"gyr": {"N": 0.3, "B": 10}, "acc": {"N": 0.06, "B": 0.1}} in display units;
// errors name the key and what was expected.
Result<Thresholds> parseThresholds(const std::string& json_text, const std::string& source);

struct ReportBoard {
  std::string slot, serial, face;
  std::vector<record::ChannelResult> channels;  // gyr and acc axes of this board
  std::optional<record::TempStats> temp;
  std::vector<record::TempPoint> temperature;  // history, may be empty
};

struct ReportInput {
  std::string title;                                      // "Session .../run1"
  std::vector<std::pair<std::string, std::string>> info;  // key, value lines on the summary
  std::vector<ReportBoard> boards;
  std::optional<fusion::WeightTable> weights;
  std::string weights_label;  // "version 3 (session 12)"
  Thresholds thresholds = defaultThresholds();
};

int pageCount(const ReportInput& in);
bool passes(const ReportBoard& b, const Thresholds& t, int* judged = nullptr);
// Called before each page with the pages done and the total, and once at the
// end with (total, total); returning false stops the report (the partial file
// is removed and the result is an Error "...: cancelled"). Any thread.
using Progress = std::function<bool(int done, int total)>;
// Writes the PDF; returns the number of pages written.
Result<int> writeReport(const ReportInput& in, const QString& pdf_path,
                        const Progress& progress = {});

}  // namespace rimu::report
