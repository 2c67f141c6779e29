// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The characterization view: start/stop an Allan session; live log-log
// OADEV curves per board and axis with their confidence bands; the -1, -1/2,
// 0, +1/2 slope markers of one channel, whose read-out points the user drags
// to move the fit regions (SlopeFit.h) with the read-outs in a table; the
// parameter table of every channel (IEEE 952 fit, display units, intervals);
// the temperature plot with the warm-up and stability indicators; progress
// and ETA. It shows CharacterizationSnapshots the owner hands it and asks
// the owner to start and stop: it runs nothing itself.
#include <QWidget>
#include <array>
#include <map>
#include <optional>

#include "data/CharacterizationData.h"
#include "allan/SlopeFit.h"

class QComboBox;
class QDoubleSpinBox;
class QCheckBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace rimu::widgets {

class CurvePlot;

class CharacterizationView : public QWidget {
  Q_OBJECT
 public:
  explicit CharacterizationView(QWidget* parent = nullptr);
  void showSnapshot(const CharacterizationSnapshot& s);
  // The session the owner started without the Start button (rimu-station
  // --characterize): the Duration and Skip warm-up boxes show it.
  void showRequest(const CharacterizationRequest& r);
  const CharacterizationSnapshot& snapshot() const { return snap_; }

  // The markers' terms, in the order of the marker table.
  static constexpr std::array<allan::Term, 4> kMarkerTerms{allan::Term::Q, allan::Term::N,
                                                           allan::Term::B, allan::Term::K};
  // Filters: sensor "gyr"/"acc", axis "x"/"y"/"z"; the channel the markers are on.
  void setSensor(const QString& s);
  void setAxis(const QString& a);
  void setMarkerChannel(const QString& name);
  QString markerChannel() const;
  // Moves a marker's region (as a drag does) and refits it.
  void setMarkerRegion(const allan::SlopeRegion& r);
  allan::SlopeRegion markerRegion(allan::Term t) const;
  allan::SlopeFitResult markerFit(allan::Term t) const;

  CurvePlot* allanPlot() const { return allan_; }
  CurvePlot* temperaturePlot() const { return temp_; }
  QTableWidget* parameterTable() const { return params_; }
  QTableWidget* markerTable() const { return markers_; }
  QString progressText() const;
  QString warmupText() const;
  // Above the parameter table: channels whose fitted model leaves the data's
  // band (their terms then come from the read-out), "" when every fit holds.
  QString fitWarningText() const;
  QString temperatureWarningText() const;

 signals:
  void startRequested(const rimu::widgets::CharacterizationRequest& r);
  void stopRequested();
  // "Compute weights" with the current parameters.
  void weightsRequested();

 private:
  void refresh();
  void refreshCurves();
  void refreshMarkers();
  void refreshTable();
  void refreshTemperatures();
  int channelIndex(const QString& name) const;
  // The fit of channel i; nullopt also when the snapshot has none for it.
  const std::optional<allan::NoiseParams>& paramsOf(size_t i) const;
  allan::SensorKind kindOf(const std::string& channel) const;

  CharacterizationSnapshot snap_;
  QPushButton* start_;
  QPushButton* stop_;
  QPushButton* weights_;
  QDoubleSpinBox* hours_;
  QCheckBox* skipWarmup_;
  QProgressBar* progress_;
  QLabel* progressLabel_;
  QLabel* warmup_;
  QComboBox* sensor_;
  QComboBox* axis_;
  QComboBox* markerCh_;
  CurvePlot* allan_;
  CurvePlot* temp_;
  QTableWidget* params_;
  QLabel* fitWarning_;
  QTableWidget* markers_;
  QLabel* warnings_;
  // Regions the user set, per channel and term (else the default).
  std::map<std::pair<std::string, int>, allan::SlopeRegion> regions_;
  uint64_t shownVersion_ = ~uint64_t(0);
};

}  // namespace rimu::widgets

Q_DECLARE_METATYPE(rimu::widgets::CharacterizationRequest)
