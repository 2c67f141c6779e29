// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The health panel: per board the frame rate (on device time), samples,
// errors and temperature; for the link the decoder's counters (frames, CRC
// errors, gaps, lost packets, skipped bytes, malformed) and the references.
// When data stop (the link dropped, the device went quiet) the device clock
// stands still, so staleness is judged on the host clock: a board without a
// sample for kStale_s shows rate 0 and "no data since HH:MM:SS", and a line
// above the table says since when the whole stream is silent.
#include <QWidget>
#include <array>

#include "session/Health.h"

class QLabel;
class QTableWidget;

namespace rimu::station {

class HealthPanel : public QWidget {
  Q_OBJECT
 public:
  explicit HealthPanel(QWidget* parent = nullptr);
  // now_host_s: host Unix time [s] (NaN: the clock now; tests pass their own).
  void showHealth(const session::HealthSnapshot& h, double now_host_s = kNaN);
  // The table's text (row, column), for tests.
  QString cell(int row, int column) const;
  QString counter(const QString& name) const;  // "crc_errors" -> its shown value
  // The silence line ("No data since 14:02:11 (13 s)"), empty while data flow.
  QString silenceText() const;
  // The isolation lines under the table, one per board with events ("b2: 1
  // axes out: acc.x inconsistent (5 events)"), as plain text; empty if none.
  QString isolationText() const;
  QTableWidget* table() const { return table_; }

  // Longer than any gap between two chunks of a healthy link at 4 Hz panel
  // updates, short enough to say so within a couple of seconds.
  static constexpr double kStale_s = 2.0;

 private:
  QTableWidget* table_;
  QLabel* silence_;
  QLabel* isolation_;
  QLabel* counters_;
  std::array<uint64_t, kMaxBoards> lastSamples_{};
  double lastT_s_ = kNaN;
  std::array<double, kMaxBoards> rate_hz_{};
  QMap<QString, QString> shown_;
};

}  // namespace rimu::station
