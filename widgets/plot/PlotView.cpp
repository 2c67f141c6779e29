// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/PlotView.h"

#include <QContextMenuEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QImage>
#include <QMenu>
#include <QMessageBox>
#include <QPainter>
#include <QSvgGenerator>

#include "plot/PlotExport.h"

namespace rimu::widgets {

PlotView::PlotView(QWidget* parent) : QWidget(parent) {}

bool renderWidgetTo(QWidget* w, const QString& path, const QString& title, QString* error) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  auto fail = [&](const QString& why) {
    if (error) *error = QWidget::tr("Cannot export the plot to %1: %2").arg(path, why);
    return false;
  };
  if (suffix == QLatin1String("svg")) {
    QSvgGenerator svg;
    svg.setFileName(path);
    svg.setSize(w->size());
    svg.setViewBox(QRect(QPoint(0, 0), w->size()));
    svg.setTitle(title);
    svg.setDescription(QStringLiteral("RIMU Station"));
    QPainter p;
    if (!p.begin(&svg)) return fail(QWidget::tr("the file cannot be written"));
    w->render(&p, QPoint(), QRegion(), QWidget::DrawChildren);
    p.end();
    // QSvgGenerator reports no write error; check the file is there.
    if (QFileInfo(path).size() <= 0) return fail(QWidget::tr("the file cannot be written"));
    return true;
  }
  if (suffix == QLatin1String("png")) {
    const qreal dpr = w->devicePixelRatioF();
    QImage img(w->size() * dpr, QImage::Format_ARGB32_Premultiplied);
    img.setDevicePixelRatio(dpr);
    img.fill(Qt::transparent);
    {
      QPainter p(&img);
      w->render(&p, QPoint(), QRegion(), QWidget::DrawChildren);
    }
    if (!img.save(path, "PNG")) return fail(QWidget::tr("the file cannot be written"));
    return true;
  }
  return fail(QWidget::tr("unknown file type \"%1\" (expected .png or .svg)").arg(suffix));
}

bool PlotView::exportTo(const QString& path, QString* error) {
  return renderWidgetTo(this, path, objectName(), error);
}

void PlotView::exportInteractively() {
  QString selected;
  const QString path =
      QFileDialog::getSaveFileName(this, tr("Export plot"), objectName() + QStringLiteral(".png"),
                                   tr("PNG image (*.png);;SVG drawing (*.svg)"), &selected);
  if (path.isEmpty()) return;
  QString error;
  if (!exportTo(path, &error)) QMessageBox::warning(this, tr("Export plot"), error);
}

void PlotView::contextMenuEvent(QContextMenuEvent* e) {
  QMenu menu(this);
  menu.addAction(tr("Export as PNG or SVG…"), this, &PlotView::exportInteractively);
  menu.addAction(tr("Reset view"), this, &PlotView::resetRequested);
  menu.exec(e->globalPos());
}

}  // namespace rimu::widgets
