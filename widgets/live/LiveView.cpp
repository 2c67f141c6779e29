// SPDX-License-Identifier: GPL-3.0-or-later
#include "live/LiveView.h"

#include <QAction>
#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "plot/Colors.h"
#include "plot/PainterPlot.h"

namespace rimu::widgets {

namespace {
// Standard gravity, 9.80665 m/s^2 (3rd CGPM 1901; ISO 80000-3): the "g" of
// accelerometer datasheets.
constexpr double kStandardGravity = 9.80665;

QString key(const QString& group, const QString& name) { return group + ':' + name; }

const char* const kAxes[] = {"x", "y", "z"};
}  // namespace

const std::vector<LiveView::SensorKind>& LiveView::sensorKinds() {
  static const std::vector<SensorKind> k = {
      {"gyr", QT_TRANSLATE_NOOP("rimu::widgets::LiveView", "Angular rate"), "deg/s",
       180.0 / std::numbers::pi},
      {"acc", QT_TRANSLATE_NOOP("rimu::widgets::LiveView", "Specific force"), "g",
       1.0 / kStandardGravity},
      {"mag", QT_TRANSLATE_NOOP("rimu::widgets::LiveView", "Magnetic field"), "uT", 1.0},
      {"temp", QT_TRANSLATE_NOOP("rimu::widgets::LiveView", "Temperature"), "degC", 1.0},
      {"att", QT_TRANSLATE_NOOP("rimu::widgets::LiveView", "AHRS attitude"), "deg", 1.0},
  };
  return k;
}

const std::vector<double>& LiveView::windowChoices() {
  static const std::vector<double> w = {1, 2, 5, 10, 30, 60, 300, 600, 1800, 3600};
  return w;
}

LiveView::LiveView(QWidget* parent) : QWidget(parent) {
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);
  top->setSpacing(2);

  // Three groups: the source toggles, the sensor and axis toggles, the
  // view's controls. On one row when the width allows, else wrapped onto two
  // or three rows (arrangeBars): a translation, many boards or a 150-200 %
  // scale must neither push the window wider than the screen nor squeeze a
  // button below its text (they read "used" for "fused" once).
  pickers_ = new QWidget;
  pickers_->setObjectName("livePickers");
  auto* bar = new QHBoxLayout(pickers_);
  bar->setContentsMargins(0, 0, 0, 0);
  bar->setSpacing(2);
  bar->addWidget(new QLabel(tr("Sources")));
  sourceRow_ = new QHBoxLayout;
  sourceRow_->setSpacing(2);
  bar->addLayout(sourceRow_);
  filters_ = new QWidget;
  filters_->setObjectName("liveFilters");
  auto* fbar = new QHBoxLayout(filters_);
  fbar->setContentsMargins(0, 0, 0, 0);
  fbar->setSpacing(2);
  fbar->addWidget(new QLabel(tr("Sensors")));
  for (const SensorKind& s : sensorKinds()) addToggle(fbar, "sensor", s.sensor);
  fbar->addSpacing(10);
  fbar->addWidget(new QLabel(tr("Axes")));
  for (const char* a : kAxes) addToggle(fbar, "axis", a);
  for (QWidget* w : {pickers_, filters_}) w->setSizePolicy(QSizePolicy::Fixed, QSizePolicy::Preferred);
  controls_ = new QWidget;
  controls_->setObjectName("liveControls");
  auto* ctl = new QHBoxLayout(controls_);
  ctl->setContentsMargins(0, 0, 0, 0);
  ctl->setSpacing(2);
  ctl->addWidget(new QLabel(tr("Window")));
  window_ = new QComboBox;
  window_->setObjectName("window");
  for (double s : windowChoices())
    window_->addItem(s < 60     ? tr("%1 s").arg(s)
                     : s < 3600 ? tr("%1 min").arg(s / 60)
                                : tr("1 h"),
                     s);
  window_->setCurrentIndex(window_->findData(60.0));
  window_->setToolTip(tr("Time window on the device clock ([ shorter, ] longer)"));
  connect(window_, &QComboBox::currentIndexChanged, this, [this] {
    if (hold_) followLive();
  });
  ctl->addWidget(window_);
  pause_ = new QToolButton;
  pause_->setObjectName("pause");
  pause_->setText(tr("Pause"));
  pause_->setCheckable(true);
  pause_->setToolTip(tr("Freeze the plots (Space); the recorder keeps going"));
  connect(pause_, &QToolButton::toggled, this, &LiveView::setPaused);
  ctl->addWidget(pause_);
  autoscaleBtn_ = new QToolButton;
  autoscaleBtn_->setObjectName("autoscale");
  autoscaleBtn_->setText(tr("Autoscale"));
  autoscaleBtn_->setCheckable(true);
  autoscaleBtn_->setChecked(true);
  autoscaleBtn_->setToolTip(tr("Fit the value axes to the data (A)"));
  connect(autoscaleBtn_, &QToolButton::toggled, this, &LiveView::setAutoscale);
  ctl->addWidget(autoscaleBtn_);
  auto* follow = new QToolButton;
  follow->setObjectName("follow");
  follow->setText(tr("Follow live"));
  follow->setToolTip(tr("Back to the newest window with autoscale (Home, double click)"));
  connect(follow, &QToolButton::clicked, this, &LiveView::followLive);
  ctl->addWidget(follow);
  // The groups' box: its minimum is the widest group (arrangeBars), not the
  // row the groups happen to sit in, so the view can be made narrower and
  // the groups wrap.
  barsBox_ = new QWidget;
  barsBox_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  bars_ = new QGridLayout(barsBox_);
  bars_->setContentsMargins(0, 0, 0, 0);
  bars_->setSpacing(2);
  top->addWidget(barsBox_);
  arrangeBars();

  for (const SensorKind& s : sensorKinds()) {
    auto* plot = new PainterPlot;
    plot->setObjectName(QStringLiteral("plot_") + s.sensor);
    plot->setTitle(tr(s.title) + QStringLiteral(" [") + s.unit + ']');
    plot->setMessage(tr("waiting for data"));
    plot->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
    top->addWidget(plot, std::string(s.sensor) == "temp" || std::string(s.sensor) == "att" ? 2 : 3);
    plot->setToolTip(
        tr("Wheel: zoom time; Ctrl+wheel: zoom values; drag: pan; Shift+drag: zoom to area; "
           "double click: follow live; right click: export"));
    connect(
        plot, &PlotView::viewportEdited, this,
        [this, plot](const PlotView::Viewport& v, bool x, bool y) { onPlotEdited(plot, v, x, y); });
    connect(plot, &PlotView::cursorMoved, this, [this, plot](double x) {
      if (std::isfinite(x)) current_ = plot;
      setCursorTime(x);
    });
    connect(plot, &PlotView::resetRequested, this, &LiveView::followLive);
    plots_.push_back(plot);
  }
  current_ = plots_.front();

  makeAction(tr("&Autoscale"), QKeySequence(Qt::Key_A), "actionAutoscale")->setCheckable(true);
  actions_.back()->setChecked(true);
  connect(actions_.back(), &QAction::toggled, this, &LiveView::setAutoscale);
  connect(makeAction(tr("&Follow live"), QKeySequence(Qt::Key_Home), "actionFollow"),
          &QAction::triggered, this, &LiveView::followLive);
  connect(makeAction(tr("Zoom &in (time)"), QKeySequence(Qt::Key_Plus), "actionZoomIn"),
          &QAction::triggered, this, [this] { zoomTime(0.5); });
  connect(makeAction(tr("Zoom &out (time)"), QKeySequence(Qt::Key_Minus), "actionZoomOut"),
          &QAction::triggered, this, [this] { zoomTime(2.0); });
  connect(makeAction(tr("Pan &left"), QKeySequence(Qt::Key_Left), "actionPanLeft"),
          &QAction::triggered, this, [this] { panTime(-0.2); });
  connect(makeAction(tr("Pan &right"), QKeySequence(Qt::Key_Right), "actionPanRight"),
          &QAction::triggered, this, [this] { panTime(0.2); });
  connect(makeAction(tr("&Shorter window"), QKeySequence(Qt::Key_BracketLeft), "actionShorter"),
          &QAction::triggered, this,
          [this] { window_->setCurrentIndex(std::max(0, window_->currentIndex() - 1)); });
  connect(makeAction(tr("&Longer window"), QKeySequence(Qt::Key_BracketRight), "actionLonger"),
          &QAction::triggered, this, [this] {
            window_->setCurrentIndex(std::min(window_->count() - 1, window_->currentIndex() + 1));
          });
  connect(makeAction(tr("&Export plot…"), QKeySequence(Qt::CTRL | Qt::Key_E), "actionExportPlot"),
          &QAction::triggered, this, [this] { currentPlot()->exportInteractively(); });
}

QAction* LiveView::makeAction(const QString& text, const QKeySequence& key, const char* name) {
  auto* a = new QAction(text, this);
  a->setObjectName(QString::fromLatin1(name));
  a->setShortcut(key);
  a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  QWidget::addAction(a);
  actions_.push_back(a);
  return a;
}

void LiveView::onPlotEdited(PlotView* plot, const PlotView::Viewport& v, bool x, bool y) {
  current_ = plot;
  if (x) holdRange(v.x0, v.x1);
  if (y) setAutoscale(false);
  tick();
}

void LiveView::holdRange(double x0_s, double x1_s) {
  if (!(x1_s > x0_s)) return;
  if (!paused_) setPaused(true);
  hold_ = true;
  holdX0_ = x0_s;
  holdX1_ = std::max(x1_s, x0_s + PainterPlot::kMinSpan_s);
}

void LiveView::followLive() {
  hold_ = false;
  setAutoscale(true);
  setPaused(false);
  tick();
}

void LiveView::zoomTime(double factor) {
  const PlotView::Viewport v = current_->viewport();
  const double mid = 0.5 * (v.x0 + v.x1);
  const double span = std::max(PainterPlot::kMinSpan_s, (v.x1 - v.x0) * factor);
  holdRange(mid - span / 2, mid + span / 2);
  tick();
}

void LiveView::panTime(double fraction) {
  const PlotView::Viewport v = current_->viewport();
  const double d = fraction * (v.x1 - v.x0);
  holdRange(v.x0 + d, v.x1 + d);
  tick();
}

void LiveView::setCursorTime(double t_s) {
  for (PlotView* p : plots_) p->setCursorX(t_s);
}

PlotView* LiveView::currentPlot() const { return current_; }

bool LiveView::exportPlot(const QString& sensor, const QString& path, QString* error) {
  PlotView* p = plotFor(sensor);
  if (!p) {
    if (error) *error = tr("No plot named \"%1\"").arg(sensor);
    return false;
  }
  return p->exportTo(path, error);
}

QToolButton* LiveView::addToggle(QHBoxLayout* row, const QString& group, const QString& name) {
  auto* b = new QToolButton;
  b->setObjectName(group + '_' + name);
  b->setText(name);
  b->setCheckable(true);
  b->setChecked(isEnabled(group, name));
  b->setAutoRaise(false);
  connect(b, &QToolButton::toggled, this, [this, group, name](bool on) {
    setEnabled(group, name, on);
    tick();
  });
  row->addWidget(b);
  return b;
}

void LiveView::setData(const LiveData* source) {
  data_ = source;
  generation_ = ~uint64_t(0);
  channels_.clear();
}

void LiveView::rebuildSources() {
  for (QToolButton* b : sourceButtons_) {
    b->hide();  // out of the layout's width at once
    b->deleteLater();
  }
  sourceButtons_.clear();
  sources_.clear();
  for (const ChannelDesc& c : channels_) {
    const QString s = QString::fromStdString(c.source);
    if (!sources_.contains(s)) sources_ << s;
  }
  for (const QString& s : sources_) {
    QToolButton* b = addToggle(sourceRow_, "source", s);
    // Shown now, not by the layout's queued show: a hidden button counts for
    // nothing in the group's width, and the groups are arranged below.
    b->setVisible(true);
    QPalette pal = b->palette();
    pal.setColor(QPalette::ButtonText, colorOf(ChannelDesc{"", s.toStdString(), "", "y"}));
    b->setPalette(pal);
    sourceButtons_.push_back(b);
  }
  arranged_ = -1;  // the pickers changed width
  pickers_->layout()->invalidate();
  arrangeBars();
}

void LiveView::setWindow_s(double s) {
  const auto& w = windowChoices();
  int best = 0;
  for (int i = 0; i < int(w.size()); ++i)
    if (std::abs(std::log(w[i] / s)) < std::abs(std::log(w[best] / s))) best = i;
  window_->setCurrentIndex(best);
}

double LiveView::window_s() const { return window_->currentData().toDouble(); }

void LiveView::setPaused(bool on) {
  if (on == paused_) return;
  paused_ = on;
  if (on && data_) pausedEnd_s_ = data_->latestTime_s();
  if (!on) hold_ = false;
  pause_->setChecked(on);
  emit pausedChanged(on);
}

void LiveView::setAutoscale(bool on) {
  if (on == autoscale_) return;
  autoscale_ = on;
  autoscaleBtn_->setChecked(on);
  if (!actions_.isEmpty()) actions_.front()->setChecked(on);
}

void LiveView::selectAll() {
  disabled_.clear();
  for (QToolButton* b : findChildren<QToolButton*>())
    if (b->isCheckable() && b != pause_ && b != autoscaleBtn_ && !b->objectName().isEmpty()) {
      const QSignalBlocker block(b);
      b->setChecked(true);
    }
}

void LiveView::setEnabled(const QString& group, const QString& name, bool on) {
  if (on)
    disabled_.erase(key(group, name));
  else
    disabled_.insert(key(group, name));
  if (auto* b = findChild<QToolButton*>(group + '_' + name)) {
    const QSignalBlocker block(b);
    b->setChecked(on);
  }
}

bool LiveView::isEnabled(const QString& group, const QString& name) const {
  return disabled_.count(key(group, name)) == 0;
}

PlotView* LiveView::plotFor(const QString& sensor) const {
  const auto& k = sensorKinds();
  for (size_t i = 0; i < k.size(); ++i)
    if (sensor == k[i].sensor) return plots_[i];
  return nullptr;
}

void LiveView::arrangeBars() {
  // Each group keeps its full width (no button is ever squeezed); the groups
  // wrap: all on one row, sources + sensors over the controls, sources over
  // sensors + controls, or one group per row.
  const int gap = 12;
  const int ws = pickers_->sizeHint().width(), wf = filters_->sizeHint().width(),
            wc = controls_->sizeHint().width(), w = width() - 8;
  const int mode = ws + wf + wc + 2 * gap <= w ? 0
                   : ws + wf + gap <= w        ? 1
                   : wf + wc + gap <= w        ? 2
                                               : 3;
  barsBox_->setMinimumWidth(std::max({ws, wf, wc}));
  if (mode == arranged_) return;
  arranged_ = mode;
  for (QWidget* x : {pickers_, filters_, controls_}) bars_->removeWidget(x);
  const Qt::Alignment left = Qt::AlignLeft, right = Qt::AlignRight;
  bars_->setHorizontalSpacing(gap);
  bars_->setColumnStretch(0, 0);
  bars_->setColumnStretch(1, 0);
  bars_->setColumnStretch(2, 1);
  switch (mode) {
    case 0:
      bars_->addWidget(pickers_, 0, 0, left);
      bars_->addWidget(filters_, 0, 1, left);
      bars_->addWidget(controls_, 0, 2, right);
      break;
    case 1:
      bars_->addWidget(pickers_, 0, 0, left);
      bars_->addWidget(filters_, 0, 1, 1, 2, left);
      bars_->addWidget(controls_, 1, 0, 1, 3, right);
      break;
    case 2:
      bars_->addWidget(pickers_, 0, 0, 1, 3, left);
      bars_->addWidget(filters_, 1, 0, left);
      bars_->addWidget(controls_, 1, 1, 1, 2, right);
      break;
    default:
      bars_->addWidget(pickers_, 0, 0, 1, 3, left);
      bars_->addWidget(filters_, 1, 0, 1, 3, left);
      bars_->addWidget(controls_, 2, 0, 1, 3, right);
      break;
  }
}

bool LiveView::controlsOnSecondRow() const { return arranged_ > 0; }

void LiveView::resizeEvent(QResizeEvent* e) {
  QWidget::resizeEvent(e);
  arrangeBars();
}

uint64_t LiveView::framesPainted() const {
  uint64_t n = 0;
  for (PlotView* p : plots_) n = std::max(n, p->paintCount());
  return n;
}

void LiveView::setMarkers(const std::vector<PlotView::Marker>& markers) {
  for (PlotView* p : plots_) {
    p->setMarkers(markers);
    p->update();
  }
}

QColor LiveView::colorOf(const ChannelDesc& c) const { return channelColor(c.source, c.axis); }

void LiveView::tick() {
  const auto& kinds = sensorKinds();
  if (!data_) return;
  if (data_->layoutGeneration() != generation_) {
    generation_ = data_->layoutGeneration();
    channels_ = data_->channels();
    rebuildSources();
  }
  const double latest = data_->latestTime_s();
  const double end = paused_ ? pausedEnd_s_ : latest;
  const double window = window_s();
  visibleSeries_ = 0;
  for (size_t k = 0; k < kinds.size(); ++k) {
    PlotView* plot = plots_[k];
    const bool sensorOn = isEnabled("sensor", kinds[k].sensor);
    ids_.clear();
    if (sensorOn)
      for (size_t i = 0; i < channels_.size(); ++i) {
        const ChannelDesc& c = channels_[i];
        if (c.sensor != kinds[k].sensor) continue;
        if (!isEnabled("source", QString::fromStdString(c.source))) continue;
        if ((c.axis == "x" || c.axis == "y" || c.axis == "z") &&
            !isEnabled("axis", QString::fromStdString(c.axis)))
          continue;
        ids_.push_back(int(i));
      }
    bool hasChannels = false;
    for (const ChannelDesc& c : channels_) hasChannels |= c.sensor == kinds[k].sensor;
    plot->setVisible(sensorOn && (hasChannels || channels_.empty()));
    if (!plot->isVisible()) continue;
    if (std::isnan(end) || ids_.empty()) {
      plot->setSeries({});
      plot->setMessage(std::isnan(end) ? tr("waiting for data") : tr("no channel selected"));
      plot->update();
      continue;
    }
    // Buckets on a grid of multiples of dt: a bucket keeps its samples from
    // one frame to the next, so the envelope does not shimmer while scrolling.
    const int n = plot->bucketsWanted();
    const double span = hold_ ? holdX1_ - holdX0_ : window;
    const double dt = span / n;
    const double t0 = hold_ ? holdX0_ : std::floor((end - window) / dt) * dt + dt;
    data_->envelopes(ids_, t0, dt, n, envs_);
    std::vector<PlotView::Series> series;
    series.reserve(ids_.size());
    float lo = INFINITY, hi = -INFINITY;
    const float scale = float(kinds[k].scale);
    for (size_t j = 0; j < ids_.size() && j < envs_.size(); ++j) {
      const ChannelDesc& c = channels_[size_t(ids_[j])];
      PlotView::Series s{QString::fromStdString(c.name), colorOf(c), std::move(envs_[j])};
      for (size_t i = 0; i < s.env.size(); ++i) {
        s.env.lo[i] *= scale;
        s.env.hi[i] *= scale;
        lo = std::fmin(lo, s.env.lo[i]);
        hi = std::fmax(hi, s.env.hi[i]);
      }
      series.push_back(std::move(s));
    }
    visibleSeries_ += int(series.size());
    PlotView::Viewport v = plot->viewport();
    v.x0 = t0;
    v.x1 = t0 + n * dt;
    if (autoscale_ && std::isfinite(lo) && std::isfinite(hi)) {
      const double pad =
          std::max(double(hi - lo) * 0.05, std::max(1e-6, std::abs(double(hi)) * 1e-3));
      v.y0 = double(lo) - pad;
      v.y1 = double(hi) + pad;
    }
    plot->setSeries(std::move(series));
    plot->setViewport(v);
    plot->setTimeOrigin(end);  // labels: seconds before the newest (or paused) sample
    plot->setMessage(std::isfinite(lo) ? QString() : tr("no samples in this window"));
    plot->update();
  }
}

QVariantMap LiveView::saveState() const {
  QStringList off;
  for (const QString& k : disabled_) off << k;
  return {{"window_s", window_s()}, {"autoscale", autoscale_}, {"disabled", off}};
}

void LiveView::restoreState(const QVariantMap& state) {
  if (state.contains("window_s")) setWindow_s(state.value("window_s").toDouble());
  if (state.contains("autoscale")) setAutoscale(state.value("autoscale").toBool());
  if (state.contains("disabled")) {
    selectAll();
    for (const QString& k : state.value("disabled").toStringList()) {
      const int colon = k.indexOf(':');
      if (colon > 0) setEnabled(k.left(colon), k.mid(colon + 1), false);
    }
  }
}

}  // namespace rimu::widgets
