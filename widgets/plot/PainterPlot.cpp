// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/PainterPlot.h"

#include <QMouseEvent>
#include <QPaintEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace rimu::widgets {

namespace {
// Fixed margins keep the plot area still while labels change (PlotJuggler
// #1380: axis label re-layout stalls a streaming plot).
constexpr int kLeft = 62, kRight = 8, kTop = 18, kBottom = 18;
// Pixels the mouse must move before a press becomes a drag.
constexpr int kDragThreshold = 4;

QString tickLabel(double v, double step) {
  const int decimals = step >= 1 ? 0 : std::min(6, int(std::ceil(-std::log10(step))));
  return QString::number(v, 'f', decimals);
}

QString valueText(double lo, double hi) {
  if (std::isnan(lo)) return QStringLiteral("–");
  if (lo == hi) return QString::number(lo, 'g', 5);
  return QString::number(lo, 'g', 4) + QStringLiteral(" … ") + QString::number(hi, 'g', 4);
}
}  // namespace

std::vector<double> niceTicks(double lo, double hi, int max_ticks) {
  std::vector<double> out;
  if (!(hi > lo) || max_ticks < 1 || !std::isfinite(lo) || !std::isfinite(hi)) return out;
  const double raw = (hi - lo) / max_ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step)
    out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return out;
}

std::vector<double> timeTicks(double lo, double hi, int max_ticks) {
  if (!(hi > lo) || max_ticks < 1 || !std::isfinite(lo) || !std::isfinite(hi)) return {};
  const double raw = (hi - lo) / max_ticks;
  if (raw <= 30) return niceTicks(lo, hi, max_ticks);
  static const double steps[] = {60,   120,  300,   600,   900,   1800,
                                 3600, 7200, 21600, 43200, 86400, 172800};
  double step = steps[std::size(steps) - 1];
  for (double s : steps)
    if (s >= raw) {
      step = s;
      break;
    }
  std::vector<double> out;
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push_back(v);
  return out;
}

QString timeLabel(double t_s, double step_s) {
  if (step_s < 60) return tickLabel(t_s, step_s) + QStringLiteral(" s");
  const bool neg = t_s < 0;
  const long long t = std::llround(std::abs(t_s));
  const long long h = t / 3600, m = (t / 60) % 60, s = t % 60;
  const QString sign = neg ? QStringLiteral("-") : QString();
  if (h == 0) return sign + QStringLiteral("%1:%2").arg(m).arg(s, 2, 10, QLatin1Char('0'));
  return sign + QStringLiteral("%1:%2:%3")
                    .arg(h)
                    .arg(m, 2, 10, QLatin1Char('0'))
                    .arg(s, 2, 10, QLatin1Char('0'));
}

int bridgeFor(const Envelope& e) {
  const size_t n = e.size();
  size_t filled = 0;
  for (size_t i = 0; i < n; ++i) filled += !std::isnan(e.lo[i]);
  if (filled < 2 || filled * 10 >= n * 9) return 0;
  return int(std::ceil(2.0 * double(n) / double(filled)));
}

PainterPlot::PainterPlot(QWidget* parent) : PlotView(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);  // we fill every pixel: no background erase
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);
}

void PainterPlot::setSeries(std::vector<Series> series) { series_ = std::move(series); }
void PainterPlot::setViewport(const Viewport& v) { view_ = v; }
void PainterPlot::setTitle(const QString& title) { title_ = title; }
void PainterPlot::setMessage(const QString& message) { message_ = message; }
void PainterPlot::setCursorX(double x) {
  if (x == cursor_ || (std::isnan(x) && std::isnan(cursor_))) return;
  cursor_ = x;
  update();
}

QRect PainterPlot::plotRect() const {
  return QRect(kLeft, kTop, std::max(1, width() - kLeft - kRight),
               std::max(1, height() - kTop - kBottom));
}

std::vector<PainterPlot::XTick> PainterPlot::xTicks(double* step_s, QString* caption) const {
  const bool relative = std::isfinite(timeOrigin_s_);
  const double origin = relative ? timeOrigin_s_ : 0.0;
  const auto ticks =
      timeTicks(view_.x0 - origin, view_.x1 - origin, std::max(2, plotRect().width() / 110));
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  double maxAbs = 0;
  for (double v : ticks) maxAbs = std::max(maxAbs, std::abs(v));
  // One format for the whole axis, its unit in the caption: seconds below a
  // minute's step, else m:ss, or h:mm:ss once a tick is an hour away.
  const bool clock = step >= 60, hours = clock && maxAbs >= 3600 - 0.5;
  if (step_s) *step_s = step;
  if (caption) {
    const QString unit = !clock ? QStringLiteral("s")
                         : hours ? QStringLiteral("h:min:s")
                                 : QStringLiteral("min:s");
    *caption = relative ? tr("time to the newest sample [%1]").arg(unit)
                        : tr("device time [%1]").arg(unit);
  }
  std::vector<XTick> out;
  out.reserve(ticks.size());
  for (double v : ticks) {
    QString label;
    if (std::abs(v) < step * 1e-9) {
      label = QStringLiteral("0");
    } else if (!clock) {
      label = tickLabel(v, step);
    } else {
      const long long t = std::llround(std::abs(v));
      const QString sign = v < 0 ? QStringLiteral("-") : QString();
      label = hours ? sign + QStringLiteral("%1:%2:%3")
                                 .arg(t / 3600)
                                 .arg((t / 60) % 60, 2, 10, QLatin1Char('0'))
                                 .arg(t % 60, 2, 10, QLatin1Char('0'))
                    : sign + QStringLiteral("%1:%2").arg(t / 60).arg(t % 60, 2, 10, QLatin1Char('0'));
    }
    out.push_back({v + origin, label});
  }
  return out;
}

int PainterPlot::bucketsWanted() const {
  return std::max(1, int(std::lround(plotRect().width() * devicePixelRatioF())));
}

double PainterPlot::xAt(double px) const {
  const QRect r = plotRect();
  return view_.x0 + (px - r.left()) / r.width() * (view_.x1 - view_.x0);
}

double PainterPlot::yAt(double py) const {
  const QRect r = plotRect();
  return view_.y0 + (r.bottom() + 1 - py) / r.height() * (view_.y1 - view_.y0);
}

std::vector<PlotView::Readout> PainterPlot::readoutAt(double x) const {
  std::vector<Readout> out;
  out.reserve(series_.size());
  for (const Series& s : series_) {
    Readout r{s.name, s.color};
    const Envelope& e = s.env;
    if (e.size() > 0 && e.dt_s > 0 && std::isfinite(x)) {
      const double fi = std::floor((x - e.t0_s) / e.dt_s);
      if (fi >= 0 && fi < double(e.size())) {
        // The bucket under x, or the nearest filled one within the bridge
        // (zoomed in below the sample period most buckets are empty).
        const long i = long(fi);
        const long reach = bridgeFor(e);
        for (long d = 0; d <= reach; ++d) {
          for (long j : {i - d, i + d}) {
            if (j < 0 || j >= long(e.size()) || std::isnan(e.lo[size_t(j)])) continue;
            r.lo = double(e.lo[size_t(j)]);
            r.hi = double(e.hi[size_t(j)]);
            break;
          }
          if (!std::isnan(r.lo)) break;
        }
      }
    }
    out.push_back(r);
  }
  return out;
}

void PainterPlot::edited(const Viewport& v, bool x, bool y) {
  view_ = v;
  update();
  emit viewportEdited(v, x, y);
}

void PainterPlot::zoomBy(double factor, bool x, bool y, double cx, double cy) {
  Viewport v = view_;
  if (x) {
    const double span = std::max(kMinSpan_s, (v.x1 - v.x0) * factor);
    const double f = (v.x1 > v.x0) ? (cx - v.x0) / (v.x1 - v.x0) : 0.5;
    v.x0 = cx - f * span;
    v.x1 = v.x0 + span;
  }
  if (y) {
    const double span = std::max(1e-12, (v.y1 - v.y0) * factor);
    const double f = (v.y1 > v.y0) ? (cy - v.y0) / (v.y1 - v.y0) : 0.5;
    v.y0 = cy - f * span;
    v.y1 = v.y0 + span;
  }
  edited(v, x, y);
}

void PainterPlot::panBy(double fx, double fy) {
  Viewport v = view_;
  const double dx = fx * (v.x1 - v.x0), dy = fy * (v.y1 - v.y0);
  v.x0 += dx;
  v.x1 += dx;
  v.y0 += dy;
  v.y1 += dy;
  edited(v, fx != 0, fy != 0);
}

void PainterPlot::wheelEvent(QWheelEvent* e) {
  const double steps = e->angleDelta().y() / 120.0;
  if (steps == 0) return;
  const QPointF pos = e->position();
  const bool valueAxis = e->modifiers() & Qt::ControlModifier;
  zoomBy(std::pow(0.8, steps), !valueAxis, valueAxis, xAt(pos.x()), yAt(pos.y()));
  e->accept();
}

void PainterPlot::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton) return PlotView::mousePressEvent(e);
  pressPos_ = dragPos_ = e->position().toPoint();
  pressView_ = view_;
  drag_ = (e->modifiers() & Qt::ShiftModifier) ? Drag::Band : Drag::Pan;
  e->accept();
}

void PainterPlot::mouseMoveEvent(QMouseEvent* e) {
  const QPoint pos = e->position().toPoint();
  const double x = xAt(pos.x());
  if (plotRect().contains(pos)) {
    setCursorX(x);
    emit cursorMoved(x);
  }
  if (drag_ == Drag::None) return;
  dragPos_ = pos;
  if (drag_ == Drag::Pan && (pos - pressPos_).manhattanLength() >= kDragThreshold) {
    const QRect r = plotRect();
    const double dx = double(pos.x() - pressPos_.x()) / r.width() * (pressView_.x1 - pressView_.x0);
    const double dy =
        double(pos.y() - pressPos_.y()) / r.height() * (pressView_.y1 - pressView_.y0);
    Viewport v = pressView_;
    v.x0 -= dx;
    v.x1 -= dx;
    v.y0 += dy;
    v.y1 += dy;
    edited(v, dx != 0, dy != 0);
  } else if (drag_ == Drag::Band) {
    update();
  }
}

void PainterPlot::mouseReleaseEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || drag_ == Drag::None) return PlotView::mouseReleaseEvent(e);
  const QPoint pos = e->position().toPoint();
  if (drag_ == Drag::Band) {
    const QRect band = QRect(pressPos_, pos).normalized().intersected(plotRect());
    if (band.width() >= kDragThreshold && band.height() >= kDragThreshold) {
      Viewport v;
      v.x0 = xAt(band.left());
      v.x1 = std::max(v.x0 + kMinSpan_s, xAt(band.right() + 1));
      v.y0 = yAt(band.bottom() + 1);
      v.y1 = yAt(band.top());
      edited(v, true, true);
    }
  }
  drag_ = Drag::None;
  update();
}

void PainterPlot::mouseDoubleClickEvent(QMouseEvent* e) {
  drag_ = Drag::None;
  emit resetRequested();
  e->accept();
}

void PainterPlot::leaveEvent(QEvent* e) {
  setCursorX(std::numeric_limits<double>::quiet_NaN());
  emit cursorMoved(std::numeric_limits<double>::quiet_NaN());
  PlotView::leaveEvent(e);
}

void PainterPlot::paintEvent(QPaintEvent*) {
  ++paints_;
  QPainter p(this);
  const QPalette& pal = palette();
  p.fillRect(rect(), pal.window());
  const QRect r = plotRect();
  p.fillRect(r, pal.base());

  // Grid and tick labels.
  const QColor grid = pal.mid().color().lighter(130);
  const QFontMetrics fm = p.fontMetrics();
  p.setPen(pal.text().color());
  p.drawText(QRect(kLeft, 0, width() - kLeft, kTop), Qt::AlignLeft | Qt::AlignVCenter, title_);
  const double sx = r.width() / (view_.x1 - view_.x0);
  const double sy = r.height() / (view_.y1 - view_.y0);
  const auto yTicks = niceTicks(view_.y0, view_.y1, std::max(3, r.height() / 22));
  const double yStep = yTicks.size() > 1 ? yTicks[1] - yTicks[0] : 1;
  for (double v : yTicks) {
    const int y = r.bottom() - int(std::lround((v - view_.y0) * sy));
    p.setPen(grid);
    p.drawLine(r.left(), y, r.right(), y);
    p.setPen(pal.text().color());
    p.drawText(QRect(0, y - fm.height() / 2, kLeft - 4, fm.height()),
               Qt::AlignRight | Qt::AlignVCenter, tickLabel(v, yStep));
  }
  // Time ticks: relative to the origin when there is one (round steps back
  // from the newest sample, so the grid stands still while data scroll).
  QString caption;
  for (const XTick& t : xTicks(nullptr, &caption)) {
    const int x = r.left() + int(std::lround((t.t_s - view_.x0) * sx));
    p.setPen(grid);
    p.drawLine(x, r.top(), x, r.bottom());
    p.setPen(pal.text().color());
    p.drawText(QRect(x - 60, r.bottom() + 1, 120, kBottom - 1), Qt::AlignCenter, t.label);
  }
  {  // The caption, right-aligned in the title row, never over the title.
    const int titleW = fm.horizontalAdvance(title_) + 16;
    const QRect capRect(kLeft + titleW, 0, std::max(0, width() - kRight - kLeft - titleW), kTop);
    p.setPen(pal.placeholderText().color());
    p.drawText(capRect, Qt::AlignRight | Qt::AlignVCenter,
               fm.elidedText(caption, Qt::ElideLeft, capRect.width()));
    p.setPen(pal.text().color());
  }

  // The series, in device pixels: bucket i is pixel column i of the plot area.
  p.save();
  p.setClipRect(r);
  const double dpr = devicePixelRatioF();
  p.scale(1.0 / dpr, 1.0 / dpr);
  const double left = r.left() * dpr, bottom = (r.bottom() + 1) * dpr - 1;
  const double ky = sy * dpr;
  const double kx = sx * dpr;
  for (const Series& s : series_) {
    const Envelope& e = s.env;
    if (e.size() == 0) continue;
    QPen pen(s.color);
    pen.setWidth(dpr >= 1.5 ? int(std::lround(dpr)) : 0);  // 0: cosmetic, one pixel
    p.setPen(pen);
    const double x0 = left + (e.t0_s - view_.x0) * kx;
    const double colW = e.dt_s * kx;  // pixels per bucket (1 when the caller asked bucketsWanted())
    const size_t bridge = size_t(bridgeFor(e));
    points_.clear();
    auto flush = [&] {
      if (points_.size() == 1) points_.push_back(points_.back());
      if (!points_.empty()) p.drawPolyline(points_.data(), int(points_.size()));
      points_.clear();
    };
    size_t empty = 0;  // empty buckets since the last filled one
    for (size_t i = 0; i < e.size(); ++i) {
      const float lo = e.lo[i], hi = e.hi[i];
      if (std::isnan(lo)) {
        if (++empty > bridge) flush();
        continue;
      }
      empty = 0;
      const int x = int(std::lround(x0 + double(i) * colW));
      // Clamp far outside values so integer coordinates cannot overflow.
      const auto ypix = [&](float v) {
        const double y = bottom - (double(v) - view_.y0) * ky;
        return int(std::clamp(y, -1e6, 1e6));
      };
      points_.emplace_back(x, ypix(lo));
      if (hi != lo) points_.emplace_back(x, ypix(hi));
    }
    flush();
  }
  p.restore();

  // Event markers (flight annotations): a dashed line and the label at the top.
  for (const Marker& m : markers_) {
    if (!(m.x >= view_.x0 && m.x <= view_.x1)) continue;
    const int mx = r.left() + int(std::lround((m.x - view_.x0) * sx));
    p.setPen(QPen(QColor(190, 90, 0), 0, Qt::DashLine));
    p.drawLine(mx, r.top(), mx, r.bottom());
    p.setPen(QColor(190, 90, 0));
    p.drawText(QRect(mx + 3, r.top() + 2, std::max(40, r.right() - mx - 4), fm.height()),
               Qt::AlignLeft | Qt::AlignVCenter, fm.elidedText(m.label, Qt::ElideRight, 160));
  }
  if (!message_.isEmpty()) {
    p.setPen(pal.placeholderText().color());
    p.drawText(r, Qt::AlignCenter, message_);
  }
  if (drag_ == Drag::Band) {
    p.setPen(QPen(pal.highlight().color(), 0, Qt::DashLine));
    p.setBrush(QColor(pal.highlight().color().red(), pal.highlight().color().green(),
                      pal.highlight().color().blue(), 40));
    p.drawRect(QRect(pressPos_, dragPos_).normalized());
    p.setBrush(Qt::NoBrush);
  }
  if (std::isfinite(cursor_) && cursor_ >= view_.x0 && cursor_ <= view_.x1) drawReadout(p, r);
  p.setPen(pal.mid().color());
  p.drawRect(r.adjusted(0, 0, -1, -1));
}

void PainterPlot::drawReadout(QPainter& p, const QRect& r) {
  const QPalette& pal = palette();
  const int cx =
      r.left() + int(std::lround((cursor_ - view_.x0) / (view_.x1 - view_.x0) * r.width()));
  p.setPen(QPen(pal.text().color(), 0, Qt::DotLine));
  p.drawLine(cx, r.top(), cx, r.bottom());
  const std::vector<Readout> values = readoutAt(cursor_);
  const QFontMetrics fm = p.fontMetrics();
  const int lineH = fm.height();
  const double span = view_.x1 - view_.x0;
  const int tDecimals = span < 1 ? 3 : span < 100 ? 2 : 1;
  const QString head =
      std::isfinite(timeOrigin_s_)
          ? tr("t = %1 s (device %2 s)")
                .arg(QString::number(cursor_ - timeOrigin_s_, 'f', tDecimals),
                     QString::number(cursor_, 'f', tDecimals))
          : tr("t = %1 s").arg(QString::number(cursor_, 'f', tDecimals));
  // Lines flow into as many columns as the plot's height needs.
  const int rows = std::max(1, r.height() / lineH - 2);
  const int n = int(values.size());
  const int cols = std::max(1, (n + rows - 1) / rows);
  std::vector<QString> texts;
  int colW = 0;
  texts.reserve(values.size());
  for (const Readout& v : values) {
    texts.push_back(v.name + QStringLiteral("  ") + valueText(v.lo, v.hi));
    colW = std::max(colW, fm.horizontalAdvance(texts.back()) + 14);
  }
  colW = std::max(colW, fm.horizontalAdvance(head) + 6);
  const int usedRows = std::min(rows, std::max(1, n));
  QRect box(0, r.top() + 4, cols * colW + 8, (usedRows + 1) * lineH + 6);
  box.moveLeft(cx + 8 + box.width() < r.right() ? cx + 8
                                                : std::max(r.left() + 2, cx - 8 - box.width()));
  QColor bg = pal.base().color();
  bg.setAlpha(225);
  p.fillRect(box, bg);
  p.setPen(pal.mid().color());
  p.drawRect(box.adjusted(0, 0, -1, -1));
  p.setPen(pal.text().color());
  p.drawText(box.left() + 4, box.top() + 3 + fm.ascent(), head);
  for (int i = 0; i < n; ++i) {
    const int col = i / rows, row = i % rows;
    const int x = box.left() + 4 + col * colW, y = box.top() + 3 + (row + 1) * lineH;
    p.fillRect(QRect(x, y + lineH / 2 - 4, 8, 8), values[size_t(i)].color);
    p.setPen(pal.text().color());
    p.drawText(x + 12, y + fm.ascent(), texts[size_t(i)]);
  }
}

}  // namespace rimu::widgets
