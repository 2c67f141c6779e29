// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/PainterPlot.h"

#include <QPaintEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

namespace rimu::widgets {

namespace {
// Fixed margins keep the plot area still while labels change (PlotJuggler
// #1380: axis label re-layout stalls a streaming plot).
constexpr int kLeft = 62, kRight = 8, kTop = 18, kBottom = 18;

QString tickLabel(double v, double step) {
  const int decimals = step >= 1 ? 0 : std::min(6, int(std::ceil(-std::log10(step))));
  return QString::number(v, 'f', decimals);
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

PainterPlot::PainterPlot(QWidget* parent) : PlotView(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);  // we fill every pixel: no background erase
}

void PainterPlot::setSeries(std::vector<Series> series) { series_ = std::move(series); }
void PainterPlot::setViewport(const Viewport& v) { view_ = v; }
void PainterPlot::setTitle(const QString& title) { title_ = title; }
void PainterPlot::setMessage(const QString& message) { message_ = message; }

QRect PainterPlot::plotRect() const {
  return QRect(kLeft, kTop, std::max(1, width() - kLeft - kRight),
               std::max(1, height() - kTop - kBottom));
}

int PainterPlot::bucketsWanted() const {
  return std::max(1, int(std::lround(plotRect().width() * devicePixelRatioF())));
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
  const auto xTicks = niceTicks(view_.x0, view_.x1, std::max(2, r.width() / 110));
  const double xStep = xTicks.size() > 1 ? xTicks[1] - xTicks[0] : 1;
  for (double v : xTicks) {
    const int x = r.left() + int(std::lround((v - view_.x0) * sx));
    p.setPen(grid);
    p.drawLine(x, r.top(), x, r.bottom());
    p.setPen(pal.text().color());
    p.drawText(QRect(x - 60, r.bottom() + 1, 120, kBottom - 1), Qt::AlignCenter,
               tickLabel(v, xStep) + QStringLiteral(" s"));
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
    points_.clear();
    auto flush = [&] {
      if (points_.size() == 1) points_.push_back(points_.back());
      if (!points_.empty()) p.drawPolyline(points_.data(), int(points_.size()));
      points_.clear();
    };
    for (size_t i = 0; i < e.size(); ++i) {
      const float lo = e.lo[i], hi = e.hi[i];
      if (std::isnan(lo)) {
        flush();
        continue;
      }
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

  if (!message_.isEmpty()) {
    p.setPen(pal.placeholderText().color());
    p.drawText(r, Qt::AlignCenter, message_);
  }
  p.setPen(pal.mid().color());
  p.drawRect(r.adjusted(0, 0, -1, -1));
}

}  // namespace rimu::widgets
