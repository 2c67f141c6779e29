// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/AttitudeView.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "attitude/AttitudeIndicator.h"
#include "attitude/Compass.h"
#include "plot/ChartsCurvePlot.h"
#include "plot/Colors.h"

namespace rimu::widgets {

namespace {
constexpr double kNoLatitude = -91;  // the latitude box's "unknown"
const QChar kDegree(0x00b0);

QString num(double v, int decimals = 3) {
  return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("–");
}
// Heading for display in [0, 360).
double heading360(double h) { return h < 0 ? h + 360 : h; }

// Heading into [lo, lo + 360).
double wrapInto(double h, double lo) {
  double w = std::fmod(h - lo, 360.0);
  if (w < 0) w += 360.0;
  return lo + w;
}

// The heading plot's window [lo, lo + 360), the same for both traces:
// [-180, 180) while the reference (else the estimate) points into the
// northern half on the circular mean, else [0, 360). So the data stay at
// least 90 deg from the edges, and near north the ESKF at -0.2 deg and the
// AHRS at +0.1 deg are drawn side by side around 0 instead of one at 359.8
// and the other at 0.1.
double headingWindow(const std::vector<double>& ref, const std::vector<double>& est) {
  constexpr double kRad = 3.14159265358979323846 / 180;
  for (const std::vector<double>* v : {&ref, &est}) {
    double sx = 0, sy = 0;
    for (double h : *v)
      if (std::isfinite(h)) sx += std::cos(h * kRad), sy += std::sin(h * kRad);
    if (sx == 0 && sy == 0) continue;
    return sx > 0 ? -180.0 : 0.0;  // mean within 90 deg of north
  }
  return 0;  // [0, 360): the compass rose
}

// Heading in [lo, lo + 360): where it wraps the curve leaves at one edge and
// comes back at the other (a NaN between breaks the line, CurvePlot's
// convention), instead of a vertical line across the plot.
void wrapHeading(CurvePlot::Curve& c, double lo) {
  const double hi = lo + 360.0;
  std::vector<double> x, y;
  x.reserve(c.x.size() + 8);
  y.reserve(c.y.size() + 8);
  for (size_t i = 0; i < c.x.size() && i < c.y.size(); ++i) {
    const double h = std::isfinite(c.y[i]) ? wrapInto(c.y[i], lo) : c.y[i];
    if (!y.empty() && std::isfinite(y.back()) && std::isfinite(h) && std::abs(h - y.back()) > 180) {
      // Crossing the top edge (rising) or the bottom one (falling): the edge
      // is reached where the unwrapped heading crosses it, linearly between
      // the samples.
      const bool up = h < y.back();
      const double unwrapped = up ? h + 360 : h - 360;
      const double edge = up ? hi : lo;
      const double f = (edge - y.back()) / (unwrapped - y.back());
      const double xe = x.back() + f * (c.x[i] - x.back());
      x.insert(x.end(), {xe, xe, xe});
      y.insert(y.end(), {edge, std::nan(""), up ? lo : hi});
    }
    x.push_back(c.x[i]);
    y.push_back(h);
  }
  c.x = std::move(x);
  c.y = std::move(y);
}

CurvePlot::Curve curve(const QString& name, const QColor& color, const std::vector<double>& x,
                       const std::vector<double>& y) {
  CurvePlot::Curve c;
  c.name = name;
  c.color = color;
  c.x = x;
  c.y = y;
  return c;
}

QTableWidget* makeTable(const QStringList& columns, const char* name) {
  auto* t = new QTableWidget(0, int(columns.size()));
  t->setObjectName(name);
  t->setHorizontalHeaderLabels(columns);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  t->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  return t;
}
void setCell(QTableWidget* t, int row, int col, const QString& text) {
  auto* it = new QTableWidgetItem(text);
  it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  t->setItem(row, col, it);
}
}  // namespace

AttitudeView::AttitudeView(QWidget* parent) : QWidget(parent) {
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);
  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Source")));
  source_ = new QComboBox;
  source_->setObjectName("source");
  source_->addItem(tr("fused"), QStringLiteral("fused"));
  source_->setToolTip(
      tr("fused: the weights view's table, else equal weights; bN: one board; "
         "stim: the STIM300 (no magnetometer: heading from the gyro only)"));
  bar->addWidget(source_);
  bar->addWidget(new QLabel(tr("Latitude")));
  latitude_ = new QDoubleSpinBox;
  latitude_->setObjectName("latitude");
  latitude_->setRange(kNoLatitude, 90);
  latitude_->setDecimals(2);
  latitude_->setSuffix(QStringLiteral(" %1").arg(kDegree));
  latitude_->setSpecialValueText(tr("unknown"));
  latitude_->setValue(kNoLatitude);
  latitude_->setToolTip(
      tr("Latitude [deg, north positive]: Earth-rate compensation and WGS-84 "
         "gravity; unknown: neither"));
  bar->addWidget(latitude_);
  bar->addWidget(new QLabel(tr("Declination")));
  declination_ = new QDoubleSpinBox;
  declination_->setObjectName("declination");
  declination_->setRange(-180, 180);
  declination_->setDecimals(2);
  declination_->setSuffix(QStringLiteral(" %1").arg(kDegree));
  declination_->setToolTip(tr("Magnetic declination [deg, east positive]"));
  bar->addWidget(declination_);
  auto* magCal = new QPushButton(tr("Mag. calibration…"));
  magCal->setObjectName("loadMagCal");
  magCal->setToolTip(
      tr("Load a magnetometer calibration (the JSON of rimu magcal --out); "
         "cancel to clear it"));
  bar->addWidget(magCal);
  magCal_ = new QLabel(tr("no mag. calibration"));
  magCal_->setObjectName("magCal");
  // As wide as its "none" text; a file name is elided to it (whole in the tooltip).
  magCal_->setMinimumWidth(magCal_->sizeHint().width() + 40);
  magCal_->setSizePolicy(QSizePolicy::Fixed, QSizePolicy::Preferred);
  bar->addWidget(magCal_);
  auto* reset = new QPushButton(tr("Reset"));
  reset->setObjectName("reset");
  reset->setToolTip(
      tr("Restart the filters and the statistics (takes the weights view's table "
         "now)"));
  bar->addWidget(reset);
  bar->addStretch(1);
  top->addLayout(bar);
  // Second row: what is shown (no restart of the filters).
  auto* view = new QHBoxLayout;
  view->addWidget(new QLabel(tr("Plot")));
  span_ = new QComboBox;
  span_->setObjectName("span");
  for (auto [label, s] : {std::pair{tr("1 min"), 60.0},
                          {tr("5 min"), 300.0},
                          {tr("30 min"), 1800.0},
                          {tr("all kept"), 0.0}})
    span_->addItem(label, s);
  span_->setCurrentIndex(1);
  view->addWidget(span_);
  alignTime_ = new QCheckBox(tr("Align time"));
  alignTime_->setObjectName("alignTime");
  alignTime_->setChecked(true);
  alignTime_->setToolTip(
      tr("Compare the reference with the estimate of the instant it describes: its delay "
         "(filter and link latency) estimated by cross-correlation of the angle rates while "
         "the cube moves, re-estimated every 5 s"));
  view->addWidget(alignTime_);
  view->addWidget(new QLabel(tr("Windows")));
  window_ = new QComboBox;
  window_->setObjectName("window");
  for (double w : {10.0, 30.0, 60.0, 300.0}) window_->addItem(tr("%1 s").arg(w), w);
  window_->setCurrentIndex(2);
  view->addWidget(window_);
  smooth_ = new QPushButton(tr("Smooth the recording"));
  smooth_->setObjectName("smooth");
  smooth_->setToolTip(
      tr("Replayed sessions: run the source's filter over the whole recording and then the "
         "smoother backwards (rimu attitude --smooth), and compare both with the AHRS"));
  view->addWidget(smooth_);
  view->addStretch(1);
  top->addLayout(view);
  smoothed_ = new QLabel;
  smoothed_->setObjectName("smoothed");
  smoothed_->setWordWrap(true);
  smoothed_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  top->addWidget(smoothed_);
  status_ = new QLabel;
  status_->setObjectName("status");
  status_->setWordWrap(true);
  top->addWidget(status_);

  auto* split = new QSplitter(Qt::Horizontal);
  auto* instruments = new QWidget;
  auto* il = new QVBoxLayout(instruments);
  il->setContentsMargins(0, 0, 0, 0);
  indicator_ = new AttitudeIndicator;
  indicator_->setObjectName("indicator");
  compass_ = new Compass;
  compass_->setObjectName("compass");
  readout_ = new QLabel;
  readout_->setObjectName("readout");
  readout_->setTextFormat(Qt::RichText);  // a small table: narrower than three long lines
  il->addWidget(indicator_, 1);
  il->addWidget(compass_, 1);
  il->addWidget(readout_);
  // Its width is that of the widest numbers it can show, from the start: the
  // view must not grow when the first estimate arrives.
  showReadout({359.99, -179.99, -179.99}, {359.99, -179.99, -179.99}, {-9.9999, -9.9999, -9.9999});
  readout_->setMinimumWidth(readout_->sizeHint().width());
  readout_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  split->addWidget(instruments);

  auto* right = new QSplitter(Qt::Vertical);
  auto* plots = new QWidget;
  auto* grid = new QGridLayout(plots);
  grid->setContentsMargins(0, 0, 0, 0);
  const QString names[3] = {tr("Heading"), tr("Pitch"), tr("Roll")};
  const char* objs[3] = {"headingPlot", "pitchPlot", "rollPlot"};
  for (int k = 0; k < 3; ++k) {
    auto* p = new ChartsCurvePlot;
    p->setObjectName(objs[k]);
    p->setTitle(names[k]);
    p->setAxes(tr("device time [s]"), CurvePlot::Scale::Linear, tr("angle [deg]"),
               CurvePlot::Scale::Linear);
    if (k == 0)
      p->setFitLimitsY(0, 360);  // the whole compass rose (moved with the data: showPlots)
    angle_[k] = p;
    grid->addWidget(p, k / 2, k % 2);
  }
  auto* d = new ChartsCurvePlot;
  d->setObjectName("differencePlot");
  d->setTitle(tr("ESKF − reference"));
  d->setAxes(tr("device time [s]"), CurvePlot::Scale::Linear, tr("difference [deg]"),
             CurvePlot::Scale::Linear);
  diff_ = d;
  grid->addWidget(d, 1, 1);
  right->addWidget(plots);

  auto* tabs = new QTabWidget;
  tabs->setObjectName("attitudeTabs");
  auto* statsPage = new QWidget;
  auto* sl = new QVBoxLayout(statsPage);
  stats_ =
      makeTable({tr("n"), tr("RMSE [deg]"), tr("mean [deg]"), tr("STD [deg]"), tr("max |d| [deg]"),
                 tr("trend ESKF [mdeg/s]"), tr("trend reference [mdeg/s]")},
                "statsTable");
  stats_->setRowCount(3);
  stats_->setVerticalHeaderLabels({names[0], names[1], names[2]});
  sl->addWidget(stats_);
  offset_ = new QLabel;
  offset_->setObjectName("offset");
  offset_->setWordWrap(true);  // the delay note is long: it wraps, the window keeps its width
  sl->addWidget(offset_);
  tabs->addTab(statsPage, tr("Statistics"));
  windows_ = makeTable(
      {tr("window [s]"), tr("heading mean [deg]"), tr("heading STD [deg]"), tr("pitch mean [deg]"),
       tr("pitch STD [deg]"), tr("roll mean [deg]"), tr("roll STD [deg]")},
      "windowsTable");
  tabs->addTab(windows_, tr("Windows"));
  auto* distPage = new QWidget;
  auto* dl = new QHBoxLayout(distPage);
  auto* dp = new ChartsCurvePlot;
  dp->setObjectName("distributionPlot");
  dp->setTitle(tr("Error distribution"));
  dp->setAxes(tr("ESKF − reference [deg]"), CurvePlot::Scale::Linear, tr("share [%]"),
              CurvePlot::Scale::Linear);
  distPlot_ = dp;
  dl->addWidget(dp, 2);
  auto* dr = new QVBoxLayout;
  distAxis_ = new QComboBox;
  distAxis_->setObjectName("distributionAxis");
  for (int k = 0; k < 3; ++k) distAxis_->addItem(names[k], k);
  dr->addWidget(distAxis_);
  distTable_ =
      makeTable({tr("n"), tr("heading RMSE [deg]"), tr("pitch RMSE [deg]"), tr("roll RMSE [deg]")},
                "distributionTable");
  dr->addWidget(distTable_, 1);
  best_ = new QLabel;
  best_->setObjectName("bestBoard");
  best_->setWordWrap(true);
  dr->addWidget(best_);
  dl->addLayout(dr, 1);
  tabs->addTab(distPage, tr("Distribution"));
  right->addWidget(tabs);
  right->setStretchFactor(0, 3);
  right->setStretchFactor(1, 2);
  split->addWidget(right);
  split->setStretchFactor(0, 0);
  split->setStretchFactor(1, 1);
  split->setSizes({240, 1000});
  top->addWidget(split, 1);

  const auto changed = [this] { emitRequest(); };
  connect(source_, &QComboBox::activated, this, changed);
  connect(latitude_, &QDoubleSpinBox::editingFinished, this, changed);
  connect(declination_, &QDoubleSpinBox::editingFinished, this, changed);
  connect(window_, &QComboBox::activated, this, changed);
  connect(span_, &QComboBox::activated, this,
          [this] { emit plotSpanChanged(span_->currentData().toDouble()); });
  connect(alignTime_, &QCheckBox::toggled, this, &AttitudeView::alignTimeChanged);
  connect(distAxis_, &QComboBox::activated, this, [this] { showDistribution(); });
  connect(reset, &QPushButton::clicked, this, &AttitudeView::resetRequested);
  connect(smooth_, &QPushButton::clicked, this, &AttitudeView::smoothRequested);
  connect(magCal, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Magnetometer calibration"), QString(), tr("Calibration (*.json);;All files (*)"));
    emit magCalibrationChosen(path);
  });
  showSnapshot(AttitudeSnapshot{});
}

AttitudeRequest AttitudeView::request() const {
  AttitudeRequest r;
  r.source = source_->currentData().toString().toStdString();
  r.latitude_deg = latitude_->value() <= kNoLatitude ? std::nan("") : latitude_->value();
  r.declination_deg = declination_->value();
  r.window_s = window_->currentData().toDouble();
  r.plot_span_s = span_->currentData().toDouble();
  r.align_time = alignTime_->isChecked();
  return r;
}

void AttitudeView::setSource(const QString& source) {
  int i = source_->findData(source);
  if (i < 0) {
    source_->addItem(source, source);
    i = source_->count() - 1;
  }
  source_->setCurrentIndex(i);
}

void AttitudeView::emitRequest() {
  error_ = false;
  emit requestChanged(request());
}

void AttitudeView::showError(const QString& message) {
  error_ = true;
  status_->setText(message);
  status_->setStyleSheet(QStringLiteral("color: #b00000"));
}

QString AttitudeView::statusText() const { return status_->text(); }
QString AttitudeView::offsetText() const { return offset_->text(); }
QString AttitudeView::bestBoardText() const { return best_->text(); }
QString AttitudeView::smoothedText() const { return smoothed_->text(); }

void AttitudeView::showSmoothed(const AttitudeSnapshot& s) {
  const SmoothedReplay& m = s.smoothed;
  smooth_->setEnabled(s.replay && m.state != SmoothedReplay::Running);
  const QString file = QFileInfo(QString::fromStdString(m.file)).fileName();
  QString text;
  QString style;
  switch (m.state) {
    case SmoothedReplay::None:
      break;  // the button's tooltip says what it needs
    case SmoothedReplay::Running:
      text = tr("Smoothing %1…").arg(file);
      break;
    case SmoothedReplay::Failed:
      text = tr("Smoothing %1 failed: %2").arg(file, QString::fromStdString(m.message));
      style = QStringLiteral("color: #b00000");
      break;
    case SmoothedReplay::Done: {
      const auto rmse = [](const std::array<attitude::DiffStats, 3>& d) {
        return tr("heading %1°, pitch %2°, roll %3°")
            .arg(d[0].rmse, 0, 'f', 3)
            .arg(d[1].rmse, 0, 'f', 3)
            .arg(d[2].rmse, 0, 'f', 3);
      };
      text = tr("%1 against its AHRS (%2 samples), RMSE: smoothed %3; online %4.")
                 .arg(file)
                 .arg(m.pairs)
                 .arg(rmse(m.smoothed), rmse(m.online));
      break;
    }
  }
  smoothed_->setText(text);
  smoothed_->setStyleSheet(style);
  smoothed_->setVisible(!text.isEmpty());
}

void AttitudeView::showSnapshot(const AttitudeSnapshot& s) {
  if (s.version != 0 && s.version == last_.version) return;
  last_ = s;
  // The selector offers what the stream has (the chosen entry kept).
  QStringList have;
  for (int i = 0; i < source_->count(); ++i) have << source_->itemData(i).toString();
  QStringList want;
  for (const auto& src : s.sources) want << QString::fromStdString(src);
  if (!want.isEmpty() && want != have) {
    const QString current = source_->currentData().toString();
    const QSignalBlocker block(source_);
    source_->clear();
    for (const QString& w : want) source_->addItem(w == "fused" ? tr("fused") : w, w);
    setSource(current);
  }
  // A long file name is elided (whole in the tooltip): the bar must not grow.
  const QString cal = s.mag_cal.empty()
                          ? tr("no mag. calibration")
                          : tr("mag. calibration: %1").arg(QString::fromStdString(s.mag_cal));
  magCal_->setText(
      magCal_->fontMetrics().elidedText(cal, Qt::ElideMiddle, magCal_->minimumWidth()));
  magCal_->setToolTip(cal);
  if (!error_) showStatus(s);
  indicator_->setAttitude(s.est_deg[1], s.est_deg[2]);
  indicator_->setReference(s.ref_deg[1], s.ref_deg[2]);
  compass_->setHeading(s.est_deg[0], s.ref_deg[0]);
  showReadout(s.est_deg, s.ref_deg, s.bias_dps);
  showPlots(s);
  showTables(s);
  showDistribution();
  showSmoothed(s);
}

void AttitudeView::showReadout(const std::array<double, 3>& est, const std::array<double, 3>& ref,
                               const std::array<double, 3>& bias) {
  const auto row = [](const QString& name, const QString& a, const QString& b, const QString& c) {
    return QStringLiteral(
               "<tr><td>%1</td><td align=right>&nbsp;%2</td><td align=right>&nbsp;%3"
               "</td><td align=right>&nbsp;%4</td></tr>")
        .arg(name.toHtmlEscaped(), a, b, c);
  };
  readout_->setText(QStringLiteral("<table cellspacing=0>") +
                    row(tr("[deg]"), tr("heading"), tr("pitch"), tr("roll")) +
                    row(tr("ESKF"), num(std::isfinite(est[0]) ? heading360(est[0]) : kNoAngle, 2),
                        num(est[1], 2), num(est[2], 2)) +
                    row(tr("AHRS"), num(std::isfinite(ref[0]) ? heading360(ref[0]) : kNoAngle, 2),
                        num(ref[1], 2), num(ref[2], 2)) +
                    row(tr("bias [deg/s]"), num(bias[0], 4), num(bias[1], 4), num(bias[2], 4)) +
                    QStringLiteral("</table>"));
}

void AttitudeView::showStatus(const AttitudeSnapshot& s) {
  // The source as the selector names it ("fused" is translated there).
  const QString src = s.source == "fused" ? tr("fused") : QString::fromStdString(s.source);
  QString text;
  bool bad = false;
  if (!s.have_data) {
    text = tr("Waiting for data: connect a source in the device panel.");
  } else if (s.source_missing) {
    text = tr("Source %1 is not in the stream: choose another.").arg(src);
    bad = true;
  } else if (!s.initialised) {
    text = tr("Initialising the filter on %1…").arg(src);
  } else if (!s.have_ahrs) {
    text = tr("No AHRS in the stream: the %1 estimate runs, but there is no reference to compare "
              "it with.")
               .arg(src);
    bad = true;
  } else {
    text = tr("%1 against the AHRS: %2 samples over %3 s.")
               .arg(src)
               .arg(s.stats[0].n)
               .arg(s.kept_s, 0, 'f', 0);
  }
  if (s.fused)
    text += QLatin1Char(' ') + (s.weights.empty()
                                    ? tr("Fused with equal weights (no weight table yet).")
                                    : tr("Fused with %1.").arg(QString::fromStdString(s.weights)));
  if (!s.error.empty()) {
    text += QLatin1Char(' ') + tr("Not run: %1").arg(QString::fromStdString(s.error));
    bad = true;
  }
  status_->setText(text);
  status_->setStyleSheet(bad ? QStringLiteral("color: #b00000") : QString());
}

void AttitudeView::showPlots(const AttitudeSnapshot& s) {
  const QColor estC = sourceColor(s.source == "fused" ? "fused" : s.source);
  const QColor refC = sourceColor("ahrs");
  for (int k = 0; k < 3; ++k) {
    if (s.plot_t_s.empty()) {
      angle_[k]->setCurves({});
      angle_[k]->setMessage(tr("no estimate against the reference yet"));
      continue;
    }
    CurvePlot::Curve e = curve(tr("ESKF (%1)").arg(QString::fromStdString(s.source)), estC,
                               s.plot_t_s, s.plot_est_deg[size_t(k)]);
    CurvePlot::Curve r = curve(tr("AHRS"), refC, s.plot_t_s, s.plot_ref_deg[size_t(k)]);
    if (k == 0) {
      const double lo = headingWindow(s.plot_ref_deg[0], s.plot_est_deg[0]);
      wrapHeading(e, lo);
      wrapHeading(r, lo);
      headingLo_ = lo;
      if (auto* p = qobject_cast<ChartsCurvePlot*>(angle_[0])) p->setFitLimitsY(lo, lo + 360);
    }
    r.dashed = true;
    angle_[k]->setMessage({});
    // New curves keep a zoom the user made (double click: fit and follow again).
    angle_[k]->setCurves({std::move(e), std::move(r)});
  }
  if (s.plot_t_s.empty()) {
    diff_->setCurves({});
    diff_->setMessage(tr("no estimate against the reference yet"));
    return;
  }
  const QColor colors[3] = {QColor(0xc0, 0x30, 0x30), QColor(0x30, 0x80, 0x30),
                            QColor(0x30, 0x50, 0xc0)};
  const QString names[3] = {tr("heading"), tr("pitch"), tr("roll")};
  std::vector<CurvePlot::Curve> c;
  for (int k = 0; k < 3; ++k)
    c.push_back(curve(names[k], colors[k], s.plot_t_s, s.plot_diff_deg[size_t(k)]));
  diff_->setMessage({});
  diff_->setCurves(std::move(c));
}

void AttitudeView::showTables(const AttitudeSnapshot& s) {
  for (int k = 0; k < 3; ++k) {
    const attitude::DiffStats& d = s.stats[size_t(k)];
    const bool have = d.n > 0;
    setCell(stats_, k, 0, QString::number(d.n));
    setCell(stats_, k, 1, have ? num(d.rmse) : QStringLiteral("–"));
    setCell(stats_, k, 2, have ? num(d.mean) : QStringLiteral("–"));
    setCell(stats_, k, 3, have ? num(d.std) : QStringLiteral("–"));
    setCell(stats_, k, 4, have ? num(d.max_abs) : QStringLiteral("–"));
    setCell(stats_, k, 5, num(s.trend_est_mdegps[size_t(k)], 2));
    setCell(stats_, k, 6, num(s.trend_ref_mdegps[size_t(k)], 2));
  }
  offset_->setText(std::isfinite(s.heading_offset_deg)
                       ? tr("Constant heading offset (ESKF − reference): %1 deg over %2 s kept.")
                             .arg(num(s.heading_offset_deg))
                             .arg(s.kept_s, 0, 'f', 0)
                       : tr("Constant heading offset: no comparison yet."));
  QString timing;
  if (!s.align_time)
    timing = tr("Time alignment off: the reference is compared at its own time stamps.");
  else if (std::isfinite(s.ref_delay_s))
    timing = tr("Reference delay %1 ms behind the estimate, removed before comparing (%2).")
                 .arg(s.ref_delay_s * 1000, 0, 'f', 1)
                 .arg(QString::fromStdString(s.align_note));
  else
    timing = s.align_note.empty() ? tr("Reference delay: not estimated yet.")
                                  : tr("Reference delay: not estimated yet (%1).")
                                        .arg(QString::fromStdString(s.align_note));
  offset_->setText(offset_->text() + QLatin1Char('\n') + timing);
  const auto& w0 = s.windows[0];
  windows_->setRowCount(int(w0.size()));
  for (size_t i = 0; i < w0.size(); ++i) {
    const int row = int(i);
    setCell(windows_, row, 0,
            QStringLiteral("%1 – %2").arg(w0[i].t0_s, 0, 'f', 0).arg(w0[i].t1_s, 0, 'f', 0));
    for (size_t k = 0; k < 3; ++k) {
      if (i >= s.windows[k].size()) continue;
      setCell(windows_, row, int(1 + 2 * k), num(s.windows[k][i].d.mean));
      setCell(windows_, row, int(2 + 2 * k), num(s.windows[k][i].d.std));
    }
  }
  distTable_->setRowCount(int(s.distributions.size()));
  QStringList rows;
  for (size_t i = 0; i < s.distributions.size(); ++i) {
    const auto& d = s.distributions[i];
    rows << distributionLabel(d, s);
    setCell(distTable_, int(i), 0, QString::number(d.stats[0].n));
    for (int k = 0; k < 3; ++k)
      setCell(distTable_, int(i), 1 + k,
              d.stats[size_t(k)].n > 0 ? num(d.stats[size_t(k)].rmse) : QStringLiteral("–"));
  }
  distTable_->setVerticalHeaderLabels(rows);
  const QString board = QString::fromStdString(s.best_board);
  best_->setText(
      s.best_board.empty() ? tr("Best board: not known yet.")
      : s.best_by_noise
          ? tr("Best board: %1, the lowest gyro white noise N in the weights table (%2 "
               "deg/sqrt(h)).")
                .arg(board, num(s.best_arw_deg_rth))
          : tr("Best board: %1, the lowest heading RMSE against the reference so far (no weights "
               "table: chosen after the fact, so its figure is optimistic).")
                .arg(board));
}

QString AttitudeView::distributionLabel(const AttitudeSnapshot::Distribution& d,
                                        const AttitudeSnapshot& s) const {
  switch (d.kind) {
    case AttitudeSnapshot::Distribution::Weighted:
      return tr("weighted fused");
    case AttitudeSnapshot::Distribution::Mean:
      return tr("mean fused");
    case AttitudeSnapshot::Distribution::BestBoard:
      break;
  }
  return tr("%1 (best board)").arg(QString::fromStdString(s.best_board));
}

void AttitudeView::showDistribution() {
  const int k = distAxis_->currentData().toInt();
  const AttitudeSnapshot& s = last_;
  std::vector<CurvePlot::Curve> c;
  const QColor colors[3] = {sourceColor("fused"), QColor(0x60, 0x60, 0x60),
                            QColor(0xd0, 0x80, 0x00)};
  for (size_t i = 0; i < s.distributions.size(); ++i) {
    const auto& d = s.distributions[i];
    if (d.stats[size_t(k)].n == 0) continue;
    c.push_back(curve(distributionLabel(d, s), colors[i % 3], s.bin_center_deg[size_t(k)],
                      d.density_pct[size_t(k)]));
  }
  distPlot_->setMessage(c.empty() ? tr("no comparison yet") : QString());
  distPlot_->setCurves(std::move(c));
  if (distPlot_->curveCount() > 0) distPlot_->fitRange();
}

}  // namespace rimu::widgets
