// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/HealthPanel.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace rimu::station {

HealthPanel::HealthPanel(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  table_ = new QTableWidget(0, 6);
  table_->setObjectName("boards");
  table_->setHorizontalHeaderLabels(
      {tr("Rate [Hz]"), tr("Samples"), tr("Errors"), tr("Temp [degC]"), tr("Status"),
       tr("Isolation")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  v->addWidget(table_, 1);
  counters_ = new QLabel;
  counters_->setObjectName("counters");
  counters_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  counters_->setWordWrap(true);
  v->addWidget(counters_);
}

QString HealthPanel::cell(int row, int column) const {
  const QTableWidgetItem* it = table_->item(row, column);
  return it ? it->text() : QString();
}

QString HealthPanel::counter(const QString& name) const { return shown_.value(name); }

void HealthPanel::showHealth(const session::HealthSnapshot& h) {
  const int n = h.n_boards;
  if (table_->rowCount() != n) {
    table_->setRowCount(n);
    QStringList names;
    for (int b = 0; b < n; ++b) {
      names << QStringLiteral("b%1").arg(b + 1);
      for (int c = 0; c < 6; ++c) table_->setItem(b, c, new QTableWidgetItem);
    }
    table_->setVerticalHeaderLabels(names);
    lastT_s_ = kNaN;
  }
  // Rates on device time, over at least one device second: the count of
  // answered frames per second, whatever the replay speed.
  bool restarted = std::isnan(lastT_s_) || h.device_t_s < lastT_s_;
  for (int b = 0; b < n; ++b) restarted |= h.boards[size_t(b)].samples < lastSamples_[size_t(b)];
  if (restarted) {
    lastT_s_ = h.device_t_s;
    for (int b = 0; b < n; ++b) lastSamples_[size_t(b)] = h.boards[size_t(b)].samples;
  } else if (h.device_t_s - lastT_s_ >= 1.0) {
    const double dt = h.device_t_s - lastT_s_;
    for (int b = 0; b < n; ++b) {
      rate_hz_[size_t(b)] = double(h.boards[size_t(b)].samples - lastSamples_[size_t(b)]) / dt;
      lastSamples_[size_t(b)] = h.boards[size_t(b)].samples;
    }
    lastT_s_ = h.device_t_s;
  }
  for (int b = 0; b < n; ++b) {
    const session::BoardHealth& bh = h.boards[size_t(b)];
    table_->item(b, 0)->setText(QString::number(rate_hz_[size_t(b)], 'f', 1));
    table_->item(b, 1)->setText(QString::number(bh.samples));
    table_->item(b, 2)->setText(QString::number(bh.errors));
    table_->item(b, 3)->setText(std::isnan(bh.temp_degC) ? QStringLiteral("-")
                                                         : QString::number(bh.temp_degC, 'f', 2));
    table_->item(b, 4)->setText(bh.error_now ? tr("ERROR") : tr("ok"));
    table_->item(b, 4)->setForeground(bh.error_now ? QColor(200, 0, 0) : palette().text().color());
    // The fault detector (fusion/FaultDetector): axes out of the fusion now,
    // isolations so far and the latest reason.
    QTableWidgetItem* iso = table_->item(b, 5);
    if (bh.isolations == 0 && bh.isolated_axes == 0)
      iso->setText(QStringLiteral("-"));
    else if (bh.isolated_axes > 0)
      iso->setText(tr("%1 axes out: %2 (%3 events)")
                       .arg(bh.isolated_axes)
                       .arg(bh.last_isolation)
                       .arg(bh.isolations));
    else
      iso->setText(tr("in (%1 events, last %2)").arg(bh.isolations).arg(bh.last_isolation));
    iso->setForeground(bh.isolated_axes > 0 ? QColor(200, 0, 0) : palette().text().color());
  }
  const DecodeStats& s = h.stats;
  shown_ = {{"frames", QString::number(s.frames)},
            {"crc_errors", QString::number(s.crc_errors)},
            {"gaps", QString::number(s.gaps)},
            {"lost_packets", QString::number(s.lost_packets)},
            {"skipped_bytes", QString::number(s.skipped_bytes)},
            {"malformed", QString::number(s.malformed)},
            {"stim_samples", QString::number(h.stim_samples)},
            {"ahrs_samples", QString::number(h.ahrs_samples)},
            {"device_t_s", std::isnan(h.device_t_s) ? QStringLiteral("-")
                                                    : QString::number(h.device_t_s, 'f', 1)}};
  QString text = tr("frames %1 · CRC errors %2 · gaps %3 (lost %4) · skipped bytes %5 · "
                    "malformed %6<br>STIM300 %7 · AHRS %8 · device time %9 s")
                     .arg(shown_["frames"], shown_["crc_errors"], shown_["gaps"],
                          shown_["lost_packets"], shown_["skipped_bytes"], shown_["malformed"],
                          shown_["stim_samples"], shown_["ahrs_samples"], shown_["device_t_s"]);
  if (!s.first_problem.empty())
    text +=
        tr("<br>first problem: %1").arg(QString::fromStdString(s.first_problem).toHtmlEscaped());
  counters_->setText(text);
}

}  // namespace rimu::station
