// SPDX-License-Identifier: GPL-3.0-or-later
#include "psd/PsdView.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <cmath>
#include <numbers>

#include "plot/ChartsCurvePlot.h"
#include "plot/Colors.h"

namespace rimu::widgets {

namespace {
// Display unit and scale of a channel's sensor (as the live view).
struct Unit {
  const char* name;
  double scale;
};
Unit unitOf(const QString& ch) {
  if (ch.contains(".gyr")) return {"deg/s", 180.0 / std::numbers::pi};
  if (ch.contains(".acc")) return {"mg", 1000.0 / 9.80665};  // standard gravity (CGPM 1901)
  if (ch.contains(".mag")) return {"uT", 1.0};
  if (ch.contains(".temp")) return {"degC", 1.0};
  return {"SI", 1.0};
}
}  // namespace

PsdView::PsdView(QWidget* parent) : QWidget(parent) {
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);
  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Channel")));
  channel_ = new QComboBox;
  channel_->setObjectName("channel");
  channel_->setMinimumContentsLength(12);
  bar->addWidget(channel_);
  bar->addWidget(new QLabel(tr("Segment")));
  segment_ = new QComboBox;
  segment_->setObjectName("segment");
  for (int n : {256, 512, 1024, 2048, 4096, 8192}) segment_->addItem(QString::number(n), n);
  segment_->setCurrentIndex(2);
  bar->addWidget(segment_);
  auto* now = new QPushButton(tr("Refresh"));
  now->setObjectName("refresh");
  bar->addWidget(now);
  // A zoom (wheel, rubber band) stays through the refreshes until this.
  auto* fit = new QPushButton(tr("Reset zoom"));
  fit->setObjectName("resetZoom");
  fit->setToolTip(tr("Fit the plot to the spectrum again (or double click the plot)"));
  bar->addWidget(fit);
  status_ = new QLabel;
  status_->setObjectName("status");
  bar->addWidget(status_, 1);
  top->addLayout(bar);
  auto* plot = new ChartsCurvePlot;
  plot->setObjectName("psdPlot");
  plot->setAxes(tr("frequency [Hz]"), CurvePlot::Scale::Log, tr("amplitude spectral density"),
                CurvePlot::Scale::Log);
  plot->setTitle(tr("Power spectral density (Welch, Hann, 50 % overlap)"));
  plot_ = plot;
  top->addWidget(plot_, 1);
  connect(now, &QPushButton::clicked, this, [this] { refresh(); });
  connect(fit, &QPushButton::clicked, plot_, &CurvePlot::fitRange);
  connect(channel_, &QComboBox::currentIndexChanged, this, [this] {
    plot_->fitRange();
    refresh();
  });
  connect(segment_, &QComboBox::currentIndexChanged, this, [this] { refresh(); });
  timer_.setInterval(2000);
  connect(&timer_, &QTimer::timeout, this, [this] {
    if (isVisible()) refresh();
  });
  timer_.start();
  plot_->setMessage(tr("No data"));
}

void PsdView::setSource(const SampleSource* s) {
  source_ = s;
  refreshChannels();
}

void PsdView::setAutoRefresh(bool on) {
  if (on)
    timer_.start();
  else
    timer_.stop();
}

void PsdView::refreshChannels() {
  QStringList names;
  if (source_)
    for (const std::string& c : source_->sampleChannels()) names << QString::fromStdString(c);
  QStringList old;
  for (int i = 0; i < channel_->count(); ++i) old << channel_->itemText(i);
  if (names == old) return;
  const QString keep = channel_->currentText();
  const QSignalBlocker block(channel_);
  channel_->clear();
  channel_->addItems(names);
  if (names.contains(keep)) channel_->setCurrentText(keep);
}

void PsdView::setChannel(const QString& name) {
  refreshChannels();
  const int i = channel_->findText(name);
  if (i >= 0) channel_->setCurrentIndex(i);
}
QString PsdView::channel() const { return channel_->currentText(); }
void PsdView::setSegment(int n) { segment_->setCurrentIndex(std::max(0, segment_->findData(n))); }
QString PsdView::statusText() const { return status_->text(); }

bool PsdView::refresh() {
  refreshChannels();
  const QString ch = channel();
  double rate = 0;
  if (!source_ || ch.isEmpty() || !source_->samples(ch.toStdString(), buf_, rate)) {
    status_->setText(tr("No samples yet: connect a device"));
    plot_->setMessage(tr("No data"));
    return false;
  }
  psd_ = allan::welch(buf_, rate, size_t(segment_->currentData().toInt()));
  if (!psd_.error.empty()) {
    status_->setText(QString::fromStdString(psd_.error));
    plot_->setMessage(QString::fromStdString(psd_.error));
    return false;
  }
  const Unit u = unitOf(ch);
  CurvePlot::Curve c;
  c.name = ch;
  const QStringList p = ch.split('.');
  c.color = channelColor(p.value(0).toStdString(), p.value(2).toStdString());
  for (size_t k = 1; k < psd_.f_hz.size(); ++k) {  // no DC on a log axis
    c.x.push_back(psd_.f_hz[k]);
    c.y.push_back(std::sqrt(psd_.psd[k]) * u.scale);
  }
  plot_->setAxes(tr("frequency [Hz]"), CurvePlot::Scale::Log,
                 tr("ASD [%1/√Hz]").arg(QString::fromLatin1(u.name)), CurvePlot::Scale::Log);
  plot_->setCurves({c});
  plot_->setMessage(QString());
  status_->setText(tr("%1 samples at %2 Hz, %3 segments, resolution %4 Hz")
                       .arg(buf_.size())
                       .arg(rate)
                       .arg(psd_.segments)
                       .arg(rate / segment_->currentData().toDouble(), 0, 'g', 3));
  return true;
}

}  // namespace rimu::widgets
