// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/AttitudeIndicator.h"

#include <QPainter>
#include <QPainterPath>

namespace rimu::widgets {

void AttitudeIndicator::setAttitude(double pitch_deg, double roll_deg) {
  pitch_ = pitch_deg;
  roll_ = roll_deg;
  update();
}

void AttitudeIndicator::setReference(double pitch_deg, double roll_deg) {
  refPitch_ = pitch_deg;
  refRoll_ = roll_deg;
  update();
}

double AttitudeIndicator::pixelsPerDegree() const { return std::min(width(), height()) / 60.0; }

void AttitudeIndicator::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const QPointF c(width() / 2.0, height() / 2.0);
  const double r = std::min(width(), height()) / 2.0 - 2;
  const double ppd = pixelsPerDegree();
  QPainterPath clip;
  clip.addEllipse(c, r, r);
  p.setClipPath(clip);
  const bool have = std::isfinite(pitch_) && std::isfinite(roll_);
  p.fillRect(rect(), have ? skyColor() : palette().color(QPalette::Mid));
  if (have) {
    // World frame: rotated against the roll, shifted by the pitch.
    p.save();
    p.translate(c);
    p.rotate(-roll_);
    p.translate(0, pitch_ * ppd);
    const double big = 4 * r + 180 * ppd;
    p.fillRect(QRectF(-big, 0, 2 * big, big), groundColor());
    p.setPen(QPen(Qt::white, 2));
    p.drawLine(QPointF(-big, 0), QPointF(big, 0));
    QFont f = font();
    f.setPointSizeF(std::max(6.0, r / 14));
    p.setFont(f);
    for (int deg = -90; deg <= 90; deg += 5) {
      if (deg == 0) continue;
      const double y = -deg * ppd;
      const double half = deg % 10 == 0 ? 0.25 * r : 0.12 * r;
      p.setPen(QPen(Qt::white, 1.5));
      p.drawLine(QPointF(-half, y), QPointF(half, y));
      if (deg % 10 == 0)
        p.drawText(QRectF(half + 3, y - 8, 30, 16), Qt::AlignLeft | Qt::AlignVCenter,
                   QString::number(std::abs(deg)));
    }
    p.restore();
    if (std::isfinite(refPitch_) && std::isfinite(refRoll_)) {
      p.save();
      p.translate(c);
      p.rotate(-refRoll_);
      p.translate(0, refPitch_ * ppd);
      p.setPen(QPen(QColor(0xff, 0xd0, 0x40), 2, Qt::DashLine));
      p.drawLine(QPointF(-r, 0), QPointF(r, 0));
      p.restore();
    }
  }
  // Roll scale (fixed) and the sky pointer (turns with the horizon).
  p.setClipping(false);
  p.translate(c);
  p.setPen(QPen(Qt::white, 2));
  for (int a : {-60, -45, -30, -20, -10, 0, 10, 20, 30, 45, 60}) {
    p.save();
    p.rotate(a);
    const double len = (a % 30 == 0) ? 0.12 * r : 0.07 * r;
    p.drawLine(QPointF(0, -r), QPointF(0, -r + len));
    p.restore();
  }
  if (have) {
    p.save();
    p.rotate(-roll_);
    QPolygonF tri;
    tri << QPointF(0, -r + 0.13 * r) << QPointF(-0.05 * r, -r + 0.22 * r)
        << QPointF(0.05 * r, -r + 0.22 * r);
    p.setBrush(Qt::white);
    p.drawPolygon(tri);
    p.restore();
  }
  // The aircraft symbol.
  p.setPen(QPen(QColor(0xff, 0x8c, 0x00), 3));
  p.drawLine(QPointF(-0.55 * r, 0), QPointF(-0.2 * r, 0));
  p.drawLine(QPointF(-0.2 * r, 0), QPointF(-0.1 * r, 0.08 * r));
  p.drawLine(QPointF(0.55 * r, 0), QPointF(0.2 * r, 0));
  p.drawLine(QPointF(0.2 * r, 0), QPointF(0.1 * r, 0.08 * r));
  p.setBrush(QColor(0xff, 0x8c, 0x00));
  p.drawEllipse(QPointF(0, 0), 3, 3);
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(palette().color(QPalette::WindowText), 1));
  p.drawEllipse(QPointF(0, 0), r, r);
  if (!have) p.drawText(QRectF(-r, 0.3 * r, 2 * r, 20), Qt::AlignCenter, tr("no attitude"));
}

}  // namespace rimu::widgets
