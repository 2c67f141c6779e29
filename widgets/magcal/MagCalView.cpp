// SPDX-License-Identifier: GPL-3.0-or-later
#include "magcal/MagCalView.h"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QSaveFile>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "plot/Colors.h"

namespace rimu::widgets {

namespace {


bool within(double v, double lo, double hi) { return v >= lo && v <= hi; }

QString mark(bool ok) {
  return ok ? QStringLiteral("<span style='color:#107010'>&#10004;</span>")
            : QStringLiteral("<span style='color:#b00000'>&#10008;</span>");
}

}  // namespace

MagCalView::MagCalView(QWidget* parent) : QWidget(parent) {
  table_ = new QTableWidget(0, 5);
  table_->setObjectName("magSources");
  table_->setHorizontalHeaderLabels(
      {tr("Source"), tr("Points"), tr("Coverage [%]"), tr("Fit error [%]"), tr("Verdict")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  connect(table_, &QTableWidget::currentCellChanged, this, [this](int row, int, int, int) {
    if (row < 0 || row >= int(snap_.sources.size()) || row == current_) return;
    current_ = row;
    updateDetails();
  });

  sphere_ = new MagSphereWidget;
  sphere_->setObjectName("magSphere");
  details_ = new QLabel;
  details_->setObjectName("magDetails");
  details_->setTextFormat(Qt::RichText);
  details_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  details_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  status_ = new QLabel(tr("Rotate the cube slowly through every orientation: the map fills as "
                          "the field directions are seen."));
  status_->setObjectName("magStatus");
  status_->setWordWrap(true);

  auto* fit = new QPushButton(tr("&Fit now"));
  fit->setObjectName("magFit");
  connect(fit, &QPushButton::clicked, this, &MagCalView::fitRequested);
  auto* clear = new QPushButton(tr("C&lear"));
  clear->setObjectName("magClear");
  connect(clear, &QPushButton::clicked, this, &MagCalView::clearRequested);
  save_ = new QPushButton(tr("&Save CAL.json…"));
  save_->setObjectName("magSave");
  save_->setEnabled(false);
  connect(save_, &QPushButton::clicked, this, &MagCalView::saveInteractively);

  auto* buttons = new QHBoxLayout;
  buttons->addWidget(fit);
  buttons->addWidget(clear);
  buttons->addWidget(save_);
  buttons->addStretch(1);

  auto* side = new QWidget;
  auto* sl = new QVBoxLayout(side);
  sl->setContentsMargins(0, 0, 0, 0);
  sl->addWidget(table_, 2);
  sl->addWidget(details_, 3);
  auto* split = new QSplitter;
  split->addWidget(sphere_);
  split->addWidget(side);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);

  auto* l = new QVBoxLayout(this);
  l->addLayout(buttons);
  l->addWidget(split, 1);
  l->addWidget(status_);
  updateDetails();
}

void MagCalView::showSnapshot(const MagCalSnapshot& s) {
  if (s.version == snap_.version && s.version != 0) return;
  const QString keep = currentSource();
  snap_ = s;
  table_->setRowCount(int(snap_.sources.size()));
  const auto& th = snap_.thresholds;
  for (int r = 0; r < int(snap_.sources.size()); ++r) {
    const MagSourceSnapshot& src = snap_.sources[size_t(r)];
    const QString verdict = src.have_fit ? (src.cal.pass ? tr("pass") : tr("fail"))
                                         : tr("no fit");
    const QString cells[5] = {
        QString::fromStdString(src.name), QString::number(src.samples),
        QString::number(src.have_fit ? src.cal.coverage_pct : src.live_coverage_pct, 'f', 1),
        src.have_fit ? QString::number(src.cal.fit_error_pct, 'f', 2) : QStringLiteral("–"),
        verdict};
    for (int c = 0; c < 5; ++c) {
      auto* it = table_->item(r, c);
      if (!it) {
        it = new QTableWidgetItem;
        table_->setItem(r, c, it);
      }
      it->setText(cells[c]);
    }
    const bool covOk = (src.have_fit ? src.cal.coverage_pct : src.live_coverage_pct) >=
                       th.min_coverage_pct;
    table_->item(r, 2)->setForeground(covOk ? QColor(0x10, 0x70, 0x10) : QColor(0xb0, 0, 0));
    table_->item(r, 4)->setForeground(!src.have_fit     ? palette().color(QPalette::Text)
                                      : src.cal.pass    ? QColor(0x10, 0x70, 0x10)
                                                        : QColor(0xb0, 0, 0));
    table_->item(r, 0)->setForeground(sourceColor(src.name));
  }
  current_ = -1;
  for (int r = 0; r < int(snap_.sources.size()); ++r)
    if (QString::fromStdString(snap_.sources[size_t(r)].name) == keep) current_ = r;
  if (current_ < 0 && !snap_.sources.empty()) current_ = 0;
  if (current_ >= 0) {
    const QSignalBlocker block(table_);
    table_->setCurrentCell(current_, 0);
  }
  updateDetails();
}

void MagCalView::setCurrentSource(const QString& name) {
  for (int r = 0; r < int(snap_.sources.size()); ++r)
    if (QString::fromStdString(snap_.sources[size_t(r)].name) == name) {
      current_ = r;
      const QSignalBlocker block(table_);
      table_->setCurrentCell(r, 0);
      updateDetails();
      return;
    }
}

QString MagCalView::currentSource() const {
  const MagSourceSnapshot* s = current();
  return s ? QString::fromStdString(s->name) : QString();
}

const MagSourceSnapshot* MagCalView::current() const {
  return current_ >= 0 && current_ < int(snap_.sources.size()) ? &snap_.sources[size_t(current_)]
                                                                : nullptr;
}

void MagCalView::updateDetails() {
  const MagSourceSnapshot* s = current();
  sphere_->setSource(s);
  save_->setEnabled(s && s->have_fit);
  if (!s) {
    details_->setText(tr("No magnetometer data yet: connect a device."));
    return;
  }
  const auto& th = snap_.thresholds;
  QString t = QStringLiteral("<b>%1</b> — %2<br>")
                  .arg(QString::fromStdString(s->name).toHtmlEscaped(),
                       s->name == "ahrs" ? tr("AHRS axes") : tr("body axes (board R_bm)"));
  if (!s->have_fit) {
    t += tr("%1 points, coverage %2 % (live).").arg(s->samples).arg(s->live_coverage_pct, 0, 'f', 1);
    if (!s->error.empty()) t += "<br>" + QString::fromStdString(s->error).toHtmlEscaped();
    details_->setText(t);
    status_->setText(tr("%1: no fit yet. Rotate the cube through every orientation, then "
                        "press Fit now.")
                         .arg(QString::fromStdString(s->name)));
    return;
  }
  const attitude::MagCalibration& c = s->cal;
  t += tr("Hard iron [µT]: %1, %2, %3")
           .arg(c.hard_iron_uT[0], 0, 'f', 2)
           .arg(c.hard_iron_uT[1], 0, 'f', 2)
           .arg(c.hard_iron_uT[2], 0, 'f', 2) +
       "<br>" + tr("Soft iron:") + "<table style='margin-left:12px'>";
  for (int i = 0; i < 3; ++i) {
    t += "<tr>";
    for (int j = 0; j < 3; ++j)
      t += QStringLiteral("<td align='right'>&nbsp;%1</td>").arg(c.soft_iron(i, j), 0, 'f', 4);
    t += "</tr>";
  }
  t += "</table>";
  t += mark(within(c.field_uT, th.min_field_uT, th.max_field_uT)) + " " +
       tr("Field: %1 µT (%2–%3)")
           .arg(c.field_uT, 0, 'f', 2)
           .arg(th.min_field_uT, 0, 'f', 0)
           .arg(th.max_field_uT, 0, 'f', 0) +
       "<br>";
  t += mark(c.fit_error_pct <= th.max_fit_error_pct) + " " +
       tr("Fit error: %1 % (≤ %2 %)")
           .arg(c.fit_error_pct, 0, 'f', 2)
           .arg(th.max_fit_error_pct, 0, 'f', 1) +
       "<br>";
  t += mark(c.coverage_pct >= th.min_coverage_pct) + " " +
       tr("Coverage: %1 % (≥ %2 %)")
           .arg(c.coverage_pct, 0, 'f', 1)
           .arg(th.min_coverage_pct, 0, 'f', 0) +
       "<br>";
  t += mark(c.max_gap_deg <= th.max_gap_deg) + " " +
       tr("Largest gap: %1° (≤ %2°)").arg(c.max_gap_deg, 0, 'f', 1).arg(th.max_gap_deg, 0, 'f', 0) +
       "<br>";
  t += mark(c.samples >= th.min_samples) + " " +
       tr("Samples: %1 (≥ %2)").arg(c.samples).arg(th.min_samples) + "<br>";
  t += "<b>" +
       (c.pass ? tr("Verdict: pass")
               : tr("Verdict: fail — %1").arg(QString::fromStdString(c.verdict).toHtmlEscaped())) +
       "</b>";
  details_->setText(t);
  status_->setText(c.pass ? tr("%1: calibration passes; save it as CAL.json for rimu attitude "
                               "--mag-cal.")
                                .arg(QString::fromStdString(s->name))
                          // Empty cells only where there are some (issue #17 item 6).
                          : (!c.directions_resolved
                                 ? tr("%1: %2 — the field has not turned yet: rotate the cube "
                                      "through many orientations.")
                             : c.coverage_pct < th.min_coverage_pct || c.max_gap_deg > th.max_gap_deg
                                 ? tr("%1: %2 — keep rotating, especially towards the empty "
                                      "cells.")
                                 : tr("%1: %2"))
                                .arg(QString::fromStdString(s->name),
                                     QString::fromStdString(c.verdict)));
}

QString MagCalView::detailsText() const { return details_->text(); }
QString MagCalView::statusText() const { return status_->text(); }

bool MagCalView::saveTo(const QString& path, QString* error) const {
  auto fail = [&](const QString& why) {
    if (error) *error = tr("Cannot save %1: %2").arg(path, why);
    return false;
  };
  const MagSourceSnapshot* s = current();
  if (!s || !s->have_fit) return fail(tr("no fit for this magnetometer yet"));
  const std::string json = s->cal.toJson();
  QSaveFile out(path);
  if (!out.open(QIODevice::WriteOnly)) return fail(out.errorString());
  if (out.write(json.data(), qint64(json.size())) != qint64(json.size()))
    return fail(out.errorString());
  if (!out.commit()) return fail(out.errorString());
  return true;
}

void MagCalView::saveInteractively() {
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Save magnetometer calibration"),
      QStringLiteral("%1-mag.json").arg(currentSource()), tr("JSON files (*.json)"));
  if (path.isEmpty()) return;
  QString error;
  if (!saveTo(path, &error))
    QMessageBox::warning(this, tr("Save magnetometer calibration"), error);
  else
    status_->setText(tr("Saved %1 (rimu attitude --source %2 --mag-cal %1).")
                         .arg(path, currentSource()));
}

// ---------------------------------------------------------------------------

MagSphereWidget::MagSphereWidget(QWidget* parent) : QWidget(parent) {
  setMinimumSize(360, 320);
  setAutoFillBackground(true);
}

void MagSphereWidget::setSource(const MagSourceSnapshot* s) {
  s_ = s;
  update();
}

void MagSphereWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const QRectF all = QRectF(rect()).adjusted(8, 8, -8, -8);
  const QColor text = palette().color(QPalette::Text);
  if (!s_) {
    p.setPen(text);
    p.drawText(all, Qt::AlignCenter, tr("No magnetometer data"));
    return;
  }
  const QFontMetricsF fm(font());
  // Top: the equal-area coverage map (azimuth across, z bands down: the
  // Lambert cylindrical projection, so every cell has the same area).
  const double mapH = std::min(all.height() * 0.36, all.width() / 2.0);
  const QRectF map(all.left(), all.top() + fm.height(), all.width(), mapH - fm.height());
  p.setPen(text);
  p.drawText(QRectF(all.left(), all.top(), all.width(), fm.height()), Qt::AlignLeft,
             tr("Coverage map (azimuth across, z from +1 at the top to -1): %1 % of the cells")
                 .arg(s_->have_fit ? s_->cal.coverage_pct : s_->live_coverage_pct, 0, 'f', 1));
  const int B = attitude::kSphereBands, S = attitude::kSphereSectors;
  uint32_t most = 1;
  for (uint32_t c : s_->cells) most = std::max(most, c);
  const double cw = map.width() / S, ch = map.height() / B;
  for (int b = 0; b < B; ++b)
    for (int k = 0; k < S; ++k) {
      const uint32_t n = s_->cells[size_t(b * S + k)];
      // Band b holds z in [-1 + 2b/B, -1 + 2(b+1)/B]: +z at the top.
      const QRectF cell(map.left() + k * cw, map.top() + (B - 1 - b) * ch, cw, ch);
      QColor fill = n == 0 ? QColor(0xe8, 0xb0, 0xb0)
                           : QColor::fromHsvF(0.33, 0.25 + 0.6 * std::sqrt(double(n) / most), 0.8);
      p.fillRect(cell.adjusted(0.5, 0.5, -0.5, -0.5), fill);
    }
  p.setPen(QPen(text, 1));
  p.setBrush(Qt::NoBrush);
  p.drawRect(map);

  // Bottom: three orthographic projections, raw grey and corrected blue.
  const double top = all.top() + mapH + 6;
  const double h = all.bottom() - top;
  const double w = all.width() / 3.0;
  const double side = std::min(w - 8, h - fm.height() - 4);
  if (side < 40) return;
  double range = 10;
  for (const auto& v : s_->raw_uT) range = std::max(range, v.cwiseAbs().maxCoeff());
  for (const auto& v : s_->corrected_uT) range = std::max(range, v.cwiseAbs().maxCoeff());
  range *= 1.08;
  const int axes[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  const char* names[3] = {"x–y", "x–z", "y–z"};
  const QColor rawColor(150, 150, 150), corrColor(30, 90, 200);
  for (int v = 0; v < 3; ++v) {
    const QRectF box(all.left() + v * w + (w - side) / 2, top + fm.height() + 2, side, side);
    p.setPen(text);
    p.drawText(QRectF(box.left(), top, side, fm.height()), Qt::AlignCenter,
               tr("%1 [µT]").arg(QString::fromUtf8(names[v])));
    p.setPen(QPen(palette().color(QPalette::Mid), 1));
    p.drawRect(box);
    const QPointF c = box.center();
    p.drawLine(QPointF(box.left(), c.y()), QPointF(box.right(), c.y()));
    p.drawLine(QPointF(c.x(), box.top()), QPointF(c.x(), box.bottom()));
    const double k = side / 2 / range;
    auto at = [&](const Eigen::Vector3d& q) {
      return QPointF(c.x() + q[axes[v][0]] * k, c.y() - q[axes[v][1]] * k);
    };
    p.setPen(Qt::NoPen);
    p.setBrush(rawColor);
    for (const auto& q : s_->raw_uT) p.drawEllipse(at(q), 1.3, 1.3);
    p.setBrush(corrColor);
    for (const auto& q : s_->corrected_uT) p.drawEllipse(at(q), 1.3, 1.3);
    if (s_->have_fit) {
      p.setBrush(Qt::NoBrush);
      p.setPen(QPen(corrColor, 1, Qt::DashLine));
      const double r = s_->cal.field_uT * k;
      p.drawEllipse(c, r, r);
    }
  }
}

}  // namespace rimu::widgets
