// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/HealthPanel.h"

#include "station/DevicePanel.h"

#include <QDateTime>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QTextDocumentFragment>
#include <QVBoxLayout>
#include <cmath>

namespace rimu::station {

HealthPanel::HealthPanel(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  silence_ = new QLabel;
  silence_->setObjectName("silence");
  silence_->setWordWrap(true);
  silence_->setStyleSheet(QStringLiteral("color: #b00000"));
  silence_->hide();
  v->addWidget(silence_);
  // Five short columns that fit the 360 px dock in either language (a sixth
  // "Isolation" column hid behind a scroll bar): the status column says
  // "2 axes out" while the fault detector keeps axes of the board out of
  // the fusion, and the line under the table tells each board's story.
  table_ = new QTableWidget(0, 5);
  table_->setObjectName("boards");
  table_->setHorizontalHeaderLabels({tr("Hz"), tr("Samples"), tr("Errors"), tr("°C"), tr("Status")});
  const QString tips[5] = {tr("Frames per second of device time in which the board answered"),
                           tr("Frames in which the board answered"),
                           tr("Frames in which the board reported an error"),
                           tr("Board temperature [°C]"),
                           tr("ok, ERROR (the board reports an error), no data (nothing for "
                              "2 s), paused (replay), or the axes the fault detector keeps "
                              "out of the fusion")};
  for (int c = 0; c < 5; ++c) table_->horizontalHeaderItem(c)->setToolTip(tips[c]);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  v->addWidget(table_, 1);
  isolation_ = new QLabel;
  isolation_->setObjectName("isolation");
  isolation_->setWordWrap(true);
  isolation_->setTextFormat(Qt::RichText);
  isolation_->hide();
  v->addWidget(isolation_);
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

QString HealthPanel::isolationText() const {
  return isolation_->isHidden() ? QString() : QTextDocumentFragment::fromHtml(isolation_->text()).toPlainText();
}

QString HealthPanel::silenceText() const { return silence_->isHidden() ? QString() : silence_->text(); }

namespace {
QString clockOf(double host_s) {
  return QDateTime::fromMSecsSinceEpoch(qint64(std::llround(host_s * 1e3)))
      .toString(QStringLiteral("HH:mm:ss"));
}
QString agoText(double s) {
  return s < 120 ? HealthPanel::tr("%1 s").arg(s, 0, 'f', 0)
                 : HealthPanel::tr("%1 min").arg(s / 60, 0, 'f', 0);
}
}  // namespace

void HealthPanel::showHealth(const session::HealthSnapshot& h, double now_host_s) {
  const double now =
      std::isfinite(now_host_s) ? now_host_s : double(QDateTime::currentMSecsSinceEpoch()) * 1e-3;
  const int n = h.n_boards;
  if (table_->rowCount() != n) {
    table_->setRowCount(n);
    QStringList names;
    for (int b = 0; b < n; ++b) {
      names << QStringLiteral("b%1").arg(b + 1);
      for (int c = 0; c < 5; ++c) table_->setItem(b, c, new QTableWidgetItem);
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
  // A paused replay is quiet on purpose; anything else without samples for
  // kStale_s of host time has stopped: rate 0, and since when.
  const bool paused = h.replay && h.replay_paused;
  QStringList details;
  for (int b = 0; b < n; ++b) {
    const session::BoardHealth& bh = h.boards[size_t(b)];
    const double last = bh.last_sample_host_s;
    const bool stale = !paused && std::isfinite(last) && now - last > kStale_s;
    if (stale) rate_hz_[size_t(b)] = 0;
    table_->item(b, 0)->setText(QString::number(rate_hz_[size_t(b)], 'f', 1));
    table_->item(b, 1)->setText(QString::number(bh.samples));
    table_->item(b, 2)->setText(QString::number(bh.errors));
    table_->item(b, 3)->setText(std::isnan(bh.temp_degC) ? QStringLiteral("-")
                                                         : QString::number(bh.temp_degC, 'f', 2));
    // The fault detector (fusion/FaultDetector): axes out of the fusion now,
    // isolations so far and the latest reason, on the board's line under
    // the table.
    QString detail;
    if (bh.isolated_axes > 0)
      detail = (bh.isolated_axes == 1 ? tr("1 axis out: %1 (%2 events)")
                                      : tr("%3 axes out: %1 (%2 events)").arg(bh.isolated_axes))
                   .arg(bh.last_isolation)
                   .arg(bh.isolations);
    else if (bh.isolations > 0)
      detail = tr("in (%1 events, last %2)").arg(bh.isolations).arg(bh.last_isolation);
    QTableWidgetItem* st = table_->item(b, 4);
    QString tip;
    if (stale) {
      st->setText(tr("no data"));
      tip = tr("The last sample of this board arrived at %1, %2 ago.")
                .arg(clockOf(last), agoText(now - last));
    } else if (paused) {
      st->setText(tr("paused"));
    } else if (bh.error_now) {
      st->setText(tr("ERROR"));
    } else if (bh.isolated_axes > 0) {
      st->setText(bh.isolated_axes == 1 ? tr("1 axis out") : tr("%1 axes out").arg(bh.isolated_axes));
    } else {
      st->setText(tr("ok"));
    }
    if (!detail.isEmpty()) tip += (tip.isEmpty() ? QString() : QStringLiteral("\n")) + detail;
    st->setToolTip(tip);
    st->setForeground(bh.error_now || stale || bh.isolated_axes > 0 ? QColor(200, 0, 0)
                                                                    : palette().text().color());
    if (!detail.isEmpty())
      details << QStringLiteral("<span style='color:%1'>b%2: %3</span>")
                     .arg(bh.isolated_axes > 0 ? QStringLiteral("#c80000")
                                               : palette().text().color().name())
                     .arg(b + 1)
                     .arg(detail.toHtmlEscaped());
  }
  isolation_->setText(details.isEmpty() ? QString()
                                        : tr("Isolation: %1").arg(details.join(QStringLiteral("<br>"))));
  isolation_->setVisible(!details.isEmpty());
  const double lastFrame = h.last_frame_host_s;
  const bool silent = !paused && std::isfinite(lastFrame) && now - lastFrame > kStale_s;
  if (silent)
    silence_->setText(tr("No data since %1 (%2): %3")
                          .arg(clockOf(lastFrame), agoText(now - lastFrame),
                               DevicePanel::stateText(h.state)));
  silence_->setVisible(silent);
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
