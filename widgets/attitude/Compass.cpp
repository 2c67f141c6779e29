// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/Compass.h"

#include <QPainter>
#include <numbers>

namespace rimu::widgets {

void Compass::setHeading(double est_deg, double ref_deg) {
  est_ = est_deg;
  ref_ = ref_deg;
  update();
}

QPointF Compass::pointAt(double heading_deg, double fraction) const {
  const double a = heading_deg * std::numbers::pi / 180;
  const double r = radius() * fraction;
  const QPointF c(width() / 2.0, (height() - 18) / 2.0);
  return c + QPointF(r * std::sin(a), -r * std::cos(a));
}

void Compass::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const double r = radius();
  const QPointF c(width() / 2.0, (height() - 18) / 2.0);
  p.setPen(QPen(palette().color(QPalette::WindowText), 1));
  p.setBrush(palette().color(QPalette::Base));
  p.drawEllipse(c, r, r);
  QFont f = font();
  f.setPointSizeF(std::max(6.0, r / 11));
  p.setFont(f);
  const char* cardinal[] = {"N", "E", "S", "W"};
  for (int d = 0; d < 360; d += 10) {
    const double len = d % 90 == 0 ? 0.14 : d % 30 == 0 ? 0.09 : 0.05;
    p.drawLine(pointAt(d, 1.0), pointAt(d, 1.0 - len));
    if (d % 30 == 0) {
      const QPointF at = pointAt(d, 0.72);
      const QString label = d % 90 == 0 ? QString::fromLatin1(cardinal[d / 90]) : QString::number(d);
      p.drawText(QRectF(at.x() - 20, at.y() - 10, 40, 20), Qt::AlignCenter, label);
    }
  }
  auto needle = [&](double h, const QColor& col, Qt::PenStyle style, double width) {
    if (!std::isfinite(h)) return;
    p.setPen(QPen(col, width, style, Qt::RoundCap));
    p.drawLine(pointAt(h + 180, 0.25), pointAt(h, 0.85));
  };
  needle(ref_, referenceColor(), Qt::DashLine, 3);
  needle(est_, needleColor(), Qt::SolidLine, 4);
  p.setBrush(palette().color(QPalette::WindowText));
  p.drawEllipse(c, 3, 3);
  auto fmt = [](double h) {
    return std::isfinite(h) ? QString::number(h < 0 ? h + 360 : h, 'f', 1) + QChar(0x00b0)
                            : QStringLiteral("–");
  };
  p.setPen(palette().color(QPalette::WindowText));
  p.setFont(font());
  p.drawText(QRectF(0, height() - 18, width(), 18), Qt::AlignCenter,
             tr("ESKF %1   reference %2").arg(fmt(est_), fmt(ref_)));
}

}  // namespace rimu::widgets
