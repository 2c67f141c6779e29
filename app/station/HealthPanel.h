// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The health panel: per board the frame rate (on device time), samples,
// errors and temperature; for the link the decoder's counters (frames, CRC
// errors, gaps, lost packets, skipped bytes, malformed) and the references.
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
  void showHealth(const session::HealthSnapshot& h);
  // The table's text (row, column), for tests.
  QString cell(int row, int column) const;
  QString counter(const QString& name) const;  // "crc_errors" -> its shown value

 private:
  QTableWidget* table_;
  QLabel* counters_;
  std::array<uint64_t, kMaxBoards> lastSamples_{};
  double lastT_s_ = kNaN;
  std::array<double, kMaxBoards> rate_hz_{};
  QMap<QString, QString> shown_;
};

}  // namespace rimu::station
