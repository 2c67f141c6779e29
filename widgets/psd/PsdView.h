// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The PSD view: Welch's amplitude spectral density (sqrt of the PSD, in
// display units per sqrt(Hz)) of any channel the source keeps, log-log, with
// the segment length to choose; refreshed every two seconds or on demand.
// A user's zoom survives the refreshes until "Reset zoom" (or a new channel).
// The samples come from a SampleSource (the station keeps the last minutes
// of every channel); the view knows nothing of threads.
#include <QTimer>
#include <QWidget>
#include <string>
#include <vector>

#include "allan/Welch.h"

class QComboBox;
class QLabel;

namespace rimu::widgets {

class CurvePlot;

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  virtual std::vector<std::string> sampleChannels() const = 0;
  // The newest samples of a channel in SI units (oldest first), and the rate.
  virtual bool samples(const std::string& channel, std::vector<double>& out,
                       double& rate_hz) const = 0;
};

class PsdView : public QWidget {
  Q_OBJECT
 public:
  explicit PsdView(QWidget* parent = nullptr);
  void setSource(const SampleSource* s);  // not owned
  void setChannel(const QString& name);
  QString channel() const;
  void setSegment(int n);
  // Recomputes now; false (with the reason shown) when it cannot.
  bool refresh();
  const allan::Psd& psd() const { return psd_; }
  CurvePlot* plot() const { return plot_; }
  QString statusText() const;
  void setAutoRefresh(bool on);

 private:
  void refreshChannels();
  const SampleSource* source_ = nullptr;
  QComboBox* channel_;
  QComboBox* segment_;
  QLabel* status_;
  CurvePlot* plot_;
  QTimer timer_;
  allan::Psd psd_;
  std::vector<double> buf_;
};

}  // namespace rimu::widgets
