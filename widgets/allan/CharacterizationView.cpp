// SPDX-License-Identifier: GPL-3.0-or-later
#include "allan/CharacterizationView.h"

#include <QBrush>
#include <QCheckBox>
#include <QColor>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "plot/ChartsCurvePlot.h"
#include "plot/Colors.h"

namespace rimu::widgets {

using allan::Term;

namespace {
QString duration(double s) {
  if (!std::isfinite(s) || s < 0) return QStringLiteral("–");
  if (s < 120) return QObject::tr("%1 s").arg(s, 0, 'f', 0);
  if (s < 7200) return QObject::tr("%1 min").arg(s / 60, 0, 'f', 1);
  return QObject::tr("%1 h").arg(s / 3600, 0, 'f', 2);
}

QString num(double v) { return QString::number(v, 'g', 3); }

// "b1.gyr.x" -> {"b1", "gyr", "x"}
QStringList parts(const std::string& ch) { return QString::fromStdString(ch).split('.'); }

// Colour of a marker line by term.
QColor termColor(Term t) {
  switch (t) {
    case Term::Q:
      return QColor(120, 120, 120);
    case Term::N:
      return QColor(0, 90, 200);
    case Term::B:
      return QColor(200, 0, 140);
    case Term::K:
      return QColor(0, 150, 60);
    case Term::R:
      return QColor(160, 110, 0);
  }
  return Qt::black;
}

const char* slopeText(Term t) {
  switch (t) {
    case Term::Q:
      return "-1";
    case Term::N:
      return "-1/2";
    case Term::B:
      return "0";
    case Term::K:
      return "+1/2";
    case Term::R:
      return "+1";
  }
  return "";
}
}  // namespace

CharacterizationView::CharacterizationView(QWidget* parent) : QWidget(parent) {
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);

  // Session controls and progress.
  auto* bar = new QHBoxLayout;
  start_ = new QPushButton(tr("Start session"));
  start_->setObjectName("start");
  stop_ = new QPushButton(tr("Stop"));
  stop_->setObjectName("stop");
  stop_->setEnabled(false);
  hours_ = new QDoubleSpinBox;
  hours_->setObjectName("hours");
  hours_->setRange(0.01, 240);
  hours_->setDecimals(2);
  hours_->setValue(48);
  hours_->setSuffix(tr(" h"));
  hours_->setToolTip(tr("Allan data wanted after warm-up, in hours of device time"));
  skipWarmup_ = new QCheckBox(tr("Skip warm-up"));
  skipWarmup_->setObjectName("skipWarmup");
  weights_ = new QPushButton(tr("Compute weights →"));
  weights_->setObjectName("computeWeights");
  weights_->setEnabled(false);
  bar->addWidget(start_);
  bar->addWidget(stop_);
  bar->addWidget(new QLabel(tr("Duration")));
  bar->addWidget(hours_);
  bar->addWidget(skipWarmup_);
  progress_ = new QProgressBar;
  progress_->setObjectName("progress");
  progress_->setRange(0, 1000);
  progress_->setTextVisible(false);
  bar->addWidget(progress_, 1);
  progressLabel_ = new QLabel(tr("No session"));
  progressLabel_->setObjectName("progressLabel");
  bar->addWidget(progressLabel_);
  bar->addWidget(weights_);
  top->addLayout(bar);
  connect(start_, &QPushButton::clicked, this, [this] {
    emit startRequested({hours_->value() * 3600.0, skipWarmup_->isChecked()});
  });
  connect(stop_, &QPushButton::clicked, this, &CharacterizationView::stopRequested);
  connect(weights_, &QPushButton::clicked, this, &CharacterizationView::weightsRequested);

  // Filters.
  auto* filters = new QHBoxLayout;
  sensor_ = new QComboBox;
  sensor_->setObjectName("sensor");
  sensor_->addItem(tr("Gyroscope"), "gyr");
  sensor_->addItem(tr("Accelerometer"), "acc");
  axis_ = new QComboBox;
  axis_->setObjectName("axis");
  for (const char* a : {"x", "y", "z"}) axis_->addItem(QString::fromLatin1(a), a);
  markerCh_ = new QComboBox;
  markerCh_->setObjectName("markerChannel");
  filters->addWidget(new QLabel(tr("Sensor")));
  filters->addWidget(sensor_);
  filters->addWidget(new QLabel(tr("Axis")));
  filters->addWidget(axis_);
  filters->addSpacing(12);
  filters->addWidget(new QLabel(tr("Slope markers on")));
  filters->addWidget(markerCh_);
  filters->addStretch(1);
  top->addLayout(filters);
  connect(sensor_, &QComboBox::currentIndexChanged, this, [this] { refresh(); });
  connect(axis_, &QComboBox::currentIndexChanged, this, [this] { refresh(); });
  connect(markerCh_, &QComboBox::currentIndexChanged, this, [this] {
    refreshCurves();
    refreshMarkers();
  });

  // Plots and tables.
  auto* split = new QSplitter(Qt::Vertical);
  auto* upper = new QSplitter(Qt::Horizontal);
  auto* allan = new ChartsCurvePlot;
  allan->setObjectName("allanPlot");
  allan->setAxes(tr("τ [s]"), CurvePlot::Scale::Log, tr("Allan deviation [SI]"),
                 CurvePlot::Scale::Log);
  allan->setTitle(tr("Overlapping Allan deviation"));
  allan->setMessage(tr("Start a session to see the curves"));
  allan_ = allan;
  upper->addWidget(allan_);
  auto* tables = new QWidget;
  auto* tl = new QVBoxLayout(tables);
  tl->setContentsMargins(0, 0, 0, 0);
  tl->addWidget(new QLabel(tr("Slope markers (drag the points on the plot)")));
  markers_ = new QTableWidget(int(kMarkerTerms.size()), 6);
  markers_->setObjectName("markerTable");
  markers_->setHorizontalHeaderLabels(
      {tr("Term"), tr("Slope"), tr("τ region [s]"), tr("Value"), tr("Interval"), tr("Unit")});
  markers_->verticalHeader()->hide();
  markers_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  markers_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  tl->addWidget(markers_, 1);
  tl->addWidget(new QLabel(tr("Noise parameters (IEEE 952 fit, 68.3 % intervals)")));
  fitWarning_ = new QLabel;
  fitWarning_->setObjectName("fitWarning");
  fitWarning_->setWordWrap(true);
  fitWarning_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold"));
  fitWarning_->hide();
  tl->addWidget(fitWarning_);
  params_ = new QTableWidget(0, 7);
  params_->setObjectName("parameterTable");
  params_->verticalHeader()->hide();
  params_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  params_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  tl->addWidget(params_, 2);
  // The tables scroll; the plot keeps the room (long "n/d" reasons must not
  // squeeze it to a strip).
  tables->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  allan->setMinimumWidth(420);
  upper->addWidget(tables);
  upper->setStretchFactor(0, 3);
  upper->setStretchFactor(1, 2);
  split->addWidget(upper);

  auto* lower = new QWidget;
  auto* ll = new QHBoxLayout(lower);
  ll->setContentsMargins(0, 0, 0, 0);
  auto* temp = new ChartsCurvePlot;
  temp->setObjectName("temperaturePlot");
  temp->setAxes(tr("device time [s]"), CurvePlot::Scale::Linear, tr("temperature [°C]"),
                CurvePlot::Scale::Linear);
  temp->setTitle(tr("Board temperatures"));
  temp_ = temp;
  ll->addWidget(temp_, 3);
  auto* side = new QVBoxLayout;
  warmup_ = new QLabel;
  warmup_->setObjectName("warmup");
  warmup_->setWordWrap(true);
  warmup_->setTextFormat(Qt::RichText);
  warnings_ = new QLabel;
  warnings_->setObjectName("warnings");
  warnings_->setWordWrap(true);
  side->addWidget(warmup_);
  side->addWidget(warnings_, 1);
  ll->addLayout(side, 1);
  split->addWidget(lower);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 1);
  top->addWidget(split, 1);

  connect(allan_, &CurvePlot::handleMoved, this, [this](int id, double x, double) {
    if (id >= 0 && id < int(kMarkerTerms.size()) && x > 0)
      setMarkerRegion(allan::regionAround(kMarkerTerms[size_t(id)], x));
  });
  refresh();
}

// The channel's index into the snapshot's curves, -1 when it has no curve
// yet: during the warm-up the channels are known (from DEVICE_INFO) but the
// curves and parameters are still empty, and the marker channel box already
// lists the names.
int CharacterizationView::channelIndex(const QString& name) const {
  const std::string n = name.toStdString();
  for (size_t i = 0; i < snap_.channels.size() && i < snap_.curves.size(); ++i)
    if (snap_.channels[i] == n) return int(i);
  return -1;
}

const std::optional<allan::NoiseParams>& CharacterizationView::paramsOf(size_t i) const {
  static const std::optional<allan::NoiseParams> none;
  return i < snap_.params.size() ? snap_.params[i] : none;
}

allan::SensorKind CharacterizationView::kindOf(const std::string& channel) const {
  return channel.find(".acc.") != std::string::npos ? allan::SensorKind::Accel
                                                    : allan::SensorKind::Gyro;
}

void CharacterizationView::setSensor(const QString& s) {
  sensor_->setCurrentIndex(std::max(0, sensor_->findData(s)));
}
void CharacterizationView::setAxis(const QString& a) {
  axis_->setCurrentIndex(std::max(0, axis_->findData(a)));
}
void CharacterizationView::setMarkerChannel(const QString& name) {
  const int i = markerCh_->findText(name);
  if (i >= 0) markerCh_->setCurrentIndex(i);
}
QString CharacterizationView::markerChannel() const { return markerCh_->currentText(); }

allan::SlopeRegion CharacterizationView::markerRegion(Term t) const {
  const std::string ch = markerChannel().toStdString();
  const auto it = regions_.find({ch, int(t)});
  if (it != regions_.end()) return it->second;
  const int i = channelIndex(markerChannel());
  if (i < 0) return allan::regionAround(t, 1.0);
  const auto& p = paramsOf(size_t(i));
  return allan::defaultRegion(snap_.curves[size_t(i)], p ? &*p : nullptr, t);
}

allan::SlopeFitResult CharacterizationView::markerFit(Term t) const {
  const int i = channelIndex(markerChannel());
  if (i < 0) return {};
  return allan::fitSlope(snap_.curves[size_t(i)], markerRegion(t));
}

void CharacterizationView::setMarkerRegion(const allan::SlopeRegion& r) {
  regions_[{markerChannel().toStdString(), int(r.term)}] = r;
  refreshCurves();
  refreshMarkers();
}

void CharacterizationView::showSnapshot(const CharacterizationSnapshot& s) {
  if (s.version == shownVersion_) return;
  shownVersion_ = s.version;
  snap_ = s;
  refresh();
}

void CharacterizationView::showRequest(const CharacterizationRequest& r) {
  hours_->setValue(r.duration_s / 3600.0);
  skipWarmup_->setChecked(r.skip_warmup);
}

QString CharacterizationView::progressText() const { return progressLabel_->text(); }
QString CharacterizationView::warmupText() const { return warmup_->text(); }

void CharacterizationView::refresh() {
  using P = CharacterizationSnapshot::Phase;
  const bool running = snap_.phase == P::WaitingForDevice || snap_.phase == P::WarmingUp ||
                       snap_.phase == P::Measuring;
  start_->setEnabled(!running);
  stop_->setEnabled(running);
  hours_->setEnabled(!running);
  skipWarmup_->setEnabled(!running);
  weights_->setEnabled(!snap_.curves.empty());
  progress_->setValue(int(std::lround(std::clamp(snap_.fraction, 0.0, 1.0) * 1000)));
  QString text;
  switch (snap_.phase) {
    case P::Idle:
      text = tr("No session");
      break;
    case P::WaitingForDevice:
      text = tr("Waiting for the device…");
      break;
    case P::WarmingUp:
      text = tr("Warming up: %1").arg(duration(snap_.warmup_s));
      break;
    case P::Measuring:
      text = tr("Measuring %1 of %2 (%3 %) — ETA %4")
                 .arg(duration(snap_.measured_s), duration(snap_.duration_s))
                 .arg(snap_.fraction * 100, 0, 'f', 1)
                 .arg(duration(snap_.speed > 0 ? snap_.remaining_s / snap_.speed : -1.0));
      break;
    case P::Done:
      text = tr("Done: %1 measured").arg(duration(snap_.measured_s));
      break;
    case P::Failed:
      text = tr("Stopped: %1").arg(QString::fromStdString(snap_.error));
      break;
  }
  progressLabel_->setText(text);

  // The marker channel list: the curves of the selected sensor and axis.
  const QString sensor = sensor_->currentData().toString(), axis = axis_->currentData().toString();
  QStringList names;
  for (const std::string& c : snap_.channels) {
    const QStringList p = parts(c);
    if (p.size() == 3 && p[1] == sensor && p[2] == axis) names << QString::fromStdString(c);
  }
  QStringList old;
  for (int i = 0; i < markerCh_->count(); ++i) old << markerCh_->itemText(i);
  if (old != names) {
    const QString keep = markerCh_->currentText();
    const QSignalBlocker block(markerCh_);
    markerCh_->clear();
    markerCh_->addItems(names);
    if (names.contains(keep)) markerCh_->setCurrentText(keep);
  }
  refreshCurves();
  refreshMarkers();
  refreshTable();
  refreshTemperatures();
}

void CharacterizationView::refreshCurves() {
  const QString sensor = sensor_->currentData().toString(), axis = axis_->currentData().toString();
  std::vector<CurvePlot::Curve> curves;
  for (size_t i = 0; i < snap_.channels.size() && i < snap_.curves.size(); ++i) {
    const QStringList p = parts(snap_.channels[i]);
    if (p.size() != 3 || p[1] != sensor || p[2] != axis) continue;
    CurvePlot::Curve c;
    c.name = QString::fromStdString(snap_.channels[i]);
    c.color = sourceColor(p[0].toStdString());
    for (const allan::DevPoint& d : snap_.curves[i].points) {
      c.x.push_back(d.tau_s);
      c.y.push_back(d.dev);
      c.lo.push_back(d.lo);
      c.hi.push_back(d.hi);
    }
    curves.push_back(std::move(c));
  }
  const bool any = !curves.empty();
  // The marker lines across the curve's tau range.
  std::vector<CurvePlot::Handle> handles;
  const int mi = channelIndex(markerChannel());
  if (mi >= 0 && !snap_.curves[size_t(mi)].points.empty()) {
    const auto& pts = snap_.curves[size_t(mi)].points;
    const double t0 = pts.front().tau_s, t1 = pts.back().tau_s;
    for (size_t k = 0; k < kMarkerTerms.size(); ++k) {
      const Term t = kMarkerTerms[k];
      const allan::SlopeFitResult f = allan::fitSlope(snap_.curves[size_t(mi)], markerRegion(t));
      if (!f.ok) continue;
      CurvePlot::Curve line;
      line.name = tr("%1 line (slope %2)").arg(allan::termName(t), slopeText(t));
      line.color = termColor(t);
      line.dashed = true;
      line.legend = false;
      for (double tau = t0; tau <= t1 * 1.0001; tau *= std::sqrt(2.0)) {
        line.x.push_back(tau);
        line.y.push_back(allan::lineAt(f, tau));
      }
      curves.push_back(std::move(line));
      const double c = markerRegion(t).center_s();
      handles.push_back(
          {int(k), QString::fromLatin1(allan::termName(t)), termColor(t), c, allan::lineAt(f, c)});
    }
  }
  allan_->setCurves(std::move(curves));
  allan_->setHandles(std::move(handles));
  allan_->setMessage(any ? QString()
                         : (snap_.phase == CharacterizationSnapshot::Phase::Idle
                                ? tr("Start a session to see the curves")
                                : tr("Collecting data: the first curve points come after a few "
                                     "seconds of measurement")));
}

void CharacterizationView::refreshMarkers() {
  const std::string ch = markerChannel().toStdString();
  const allan::SensorKind kind = kindOf(ch);
  for (size_t k = 0; k < kMarkerTerms.size(); ++k) {
    const Term t = kMarkerTerms[k];
    const allan::SlopeRegion r = markerRegion(t);
    const allan::SlopeFitResult f = markerFit(t);
    const allan::TermUnit& u = allan::termUnit(kind, t);
    const QStringList cells = {
        QString::fromLatin1(allan::termName(t)),
        QString::fromLatin1(slopeText(t)),
        QStringLiteral("%1 – %2").arg(num(r.tau_lo_s), num(r.tau_hi_s)),
        f.ok ? num(f.value_si * u.display_per_si) : tr("no points"),
        f.ok ? QStringLiteral("[%1, %2]")
                   .arg(num(f.lo_si * u.display_per_si), num(f.hi_si * u.display_per_si))
             : QString(),
        QString::fromLatin1(u.display)};
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = markers_->item(int(k), c);
      if (!item) markers_->setItem(int(k), c, item = new QTableWidgetItem);
      item->setText(cells[c]);
      if (c == 0) item->setForeground(termColor(t));
    }
  }
}

void CharacterizationView::refreshTable() {
  const QString sensor = sensor_->currentData().toString();
  const allan::SensorKind kind =
      sensor == QLatin1String("acc") ? allan::SensorKind::Accel : allan::SensorKind::Gyro;
  QStringList head = {tr("Channel")};
  for (Term t : {Term::N, Term::B, Term::K})
    head << QStringLiteral("%1 [%2]").arg(allan::termName(t), allan::termUnit(kind, t).display)
         << tr("%1 interval").arg(allan::termName(t));
  params_->setHorizontalHeaderLabels(head);
  std::vector<size_t> rows;
  for (size_t i = 0; i < snap_.channels.size(); ++i) {
    const QStringList p = parts(snap_.channels[i]);
    if (p.size() == 3 && p[1] == sensor) rows.push_back(i);
  }
  params_->setRowCount(int(rows.size()));
  // What the user must not miss comes first: where the model does not fit.
  QString warn;
  for (size_t i : rows) {
    const auto& p = paramsOf(i);
    if (p && !p->warning.empty())
      warn += QStringLiteral("%1: %2\n").arg(QString::fromStdString(snap_.channels[i]),
                                             QString::fromStdString(p->warning));
  }
  fitWarning_->setText(warn.trimmed());
  fitWarning_->setVisible(!warn.isEmpty());
  for (size_t r = 0; r < rows.size(); ++r) {
    const size_t i = rows[r];
    QStringList cells = {QString::fromStdString(snap_.channels[i])};
    QStringList tips = {QString()};
    std::vector<bool> readout = {false};
    const auto& p = paramsOf(i);
    for (Term t : {Term::N, Term::B, Term::K}) {
      const double k = allan::termUnit(kind, t).display_per_si;
      if (p && (*p)[t].determined) {
        const bool ro = (*p)[t].source == allan::ParamSource::Readout;
        cells << (ro ? tr("%1 (read-out)").arg(num((*p)[t].value * k)) : num((*p)[t].value * k))
              << QStringLiteral("[%1, %2]").arg(num((*p)[t].lo * k), num((*p)[t].hi * k));
        const QString tip = QString::fromStdString((*p)[t].note);
        tips << tip << tip;
        readout.push_back(ro);
        readout.push_back(ro);
      } else {
        cells << tr("n/d") << (p ? QString::fromStdString((*p)[t].reason) : tr("no fit yet"));
        tips << QString() << QString();
        readout.push_back(false);
        readout.push_back(false);
      }
    }
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = params_->item(int(r), c);
      if (!item) params_->setItem(int(r), c, item = new QTableWidgetItem);
      item->setText(cells[c]);
      item->setToolTip(tips[c]);
      item->setBackground(readout[size_t(c)] ? QBrush(QColor(255, 224, 192)) : QBrush());
      if (c == 0) item->setForeground(sourceColor(parts(snap_.channels[i])[0].toStdString()));
    }
  }
}

void CharacterizationView::refreshTemperatures() {
  std::vector<CurvePlot::Curve> curves;
  const size_t boards = snap_.temp_degC.size();
  for (size_t b = 0; b < boards; ++b) {
    CurvePlot::Curve c;
    c.name = QStringLiteral("b%1").arg(b + 1);
    c.color = sourceColor(c.name.toStdString());
    c.x = snap_.temp_t_s;
    c.y = snap_.temp_degC[b];
    c.x.resize(std::min(c.x.size(), c.y.size()));
    curves.push_back(std::move(c));
    // The stability band around the settled temperature.
    if (b < snap_.settled_degC.size() && std::isfinite(snap_.settled_degC[b]) &&
        !snap_.temp_t_s.empty()) {
      for (double sign : {-1.0, 1.0}) {
        CurvePlot::Curve band;
        band.name = QStringLiteral("b%1 ±%2 °C").arg(b + 1).arg(snap_.band_degC);
        band.color = sourceColor("b" + std::to_string(b + 1));
        band.dashed = true;
        band.legend = false;
        band.x = {snap_.temp_t_s.front(), snap_.temp_t_s.back()};
        const double v = snap_.settled_degC[b] + sign * snap_.band_degC;
        band.y = {v, v};
        curves.push_back(std::move(band));
      }
    }
  }
  temp_->setCurves(std::move(curves));
  temp_->setMessage(boards == 0 ? tr("No temperatures yet") : QString());

  // Warm-up indicator: every board's drift against the threshold.
  QString html;
  using P = CharacterizationSnapshot::Phase;
  if (snap_.phase == P::WarmingUp)
    html += tr("<b>Warming up</b> — settled when every board drifts less than %1 °C/min")
                .arg(snap_.drift_threshold_degC_per_min);
  else if (snap_.phase == P::Measuring || snap_.phase == P::Done) {
    // Only a warm-up that ended by settling "settled"; skipped, timed out or
    // impossible (no temperatures) say so.
    const QString note = QString::fromStdString(snap_.warmup_note);
    if (note.isEmpty() || note.startsWith(QLatin1String("every board drifts")))
      html += tr("<b>Settled</b> after %1; stability band ±%2 °C")
                  .arg(duration(snap_.warmup_s))
                  .arg(snap_.band_degC);
    else if (note == QLatin1String("warm-up skipped"))
      html += tr("<b>Warm-up skipped</b>; stability band ±%1 °C around the first measured second")
                  .arg(snap_.band_degC);
    else
      html += tr("<b>Not settled</b>: %1").arg(note.toHtmlEscaped());
  }
  html += QStringLiteral("<br>");
  for (size_t b = 0; b < snap_.drift_degC_per_min.size(); ++b) {
    const double d = snap_.drift_degC_per_min[b];
    const bool ok = std::isfinite(d) && std::abs(d) < snap_.drift_threshold_degC_per_min;
    html += QStringLiteral("<span style='color:%1'>●</span> b%2 %3 °C/min<br>")
                .arg(!std::isfinite(d) ? "gray"
                     : ok              ? "green"
                                       : "#c06000")
                .arg(b + 1)
                .arg(std::isfinite(d) ? QString::number(d, 'f', 3) : QStringLiteral("–"));
  }
  warmup_->setText(html);
  QString w;
  for (const std::string& s : snap_.warnings) w += QString::fromStdString(s) + '\n';
  bool anyTemp = false;
  for (const auto& b : snap_.temp_degC)
    for (double v : b) anyTemp = anyTemp || std::isfinite(v);
  warnings_->setText(!w.isEmpty() ? w.trimmed()
                     : anyTemp    ? tr("No temperature warnings")
                                  : tr("No temperatures: the band cannot be checked"));
}

QString CharacterizationView::fitWarningText() const {
  return fitWarning_->isVisible() || !fitWarning_->text().isEmpty() ? fitWarning_->text()
                                                                     : QString();
}

QString CharacterizationView::temperatureWarningText() const { return warnings_->text(); }

}  // namespace rimu::widgets
